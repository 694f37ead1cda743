/// \file bench_codec.cpp
/// Rate-distortion benchmark of the .rmz codec (imaging/rmz_codec.hpp) against JPEG, WebP and
/// JPEG 2000 through OpenCV's encoders, each at the best quality setting whose whole output fits
/// the same byte budget, PSNR on the same 8-bit image (grey or colour).
///
///   bench_codec [--out DIR] [--bpp 0.05,0.1,0.25,0.5] IMAGE...
///
/// Prints a markdown table (PSNR in dB, "cannot" when no setting fits; riemesh encode and decode
/// times), and with --out writes DIR/codec_rd.png (PSNR against bpp, one panel per image) and
/// DIR/codec_side.png (a crop of the first image at 0.1 bpp: original, riemesh, WebP, JPEG 2000).

#include "riemesh/imaging/image_quality.hpp"
#include "riemesh/imaging/image_values.hpp"
#include "riemesh/imaging/rmz_codec.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace riemesh;

struct Point {
    double bpp = 0, psnr = 0;  ///< psnr < 0: cannot fit
    cv::Mat picture;
};

/// The best PSNR of an OpenCV codec whose output fits `budget` bytes, over quality settings
/// lo..hi (bisection for the largest fitting setting, then its four neighbours below).
Point bestOpenCv(const cv::Mat& image, const std::string& ext, int param, int lo, int hi, std::size_t budget) {
    auto encode = [&](int q, Point& p) {
        std::vector<std::uint8_t> buf;
        cv::imencode(ext, image, buf, {param, q});
        if (buf.size() > budget) return false;
        cv::Mat d = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
        if (d.channels() != image.channels())
            cv::cvtColor(d, d, image.channels() == 1 ? cv::COLOR_BGR2GRAY : cv::COLOR_GRAY2BGR);
        const double s = imaging::psnr(image, d);
        if (s > p.psnr) p = {double(buf.size()) * 8.0 / double(image.total()), s, d};
        return true;
    };
    Point best{0, -1, {}};
    if (!encode(lo, best)) return best;
    int a = lo, b = hi + 1;  // a fits, b does not (or is past the range)
    while (b - a > 1) {
        const int m = (a + b) / 2;
        (encode(m, best) ? a : b) = m;
    }
    for (int q = a - 1; q >= std::max(lo, a - 4); --q) encode(q, best);
    return best;
}

struct Row {
    std::string image;
    double bpp;
    Point rmz, jpeg, webp, j2k;
    double encodeSeconds = 0, decodeMs = 0;
    std::size_t vertices = 0;
};

std::string cell(const Point& p) {
    if (p.psnr < 0) return "cannot";
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", p.psnr);
    return b;
}

Row measure(const std::string& name, const cv::Mat& image, double bpp) {
    Row r{name, bpp, {}, {}, {}, {}};
    const auto budget = std::size_t(bpp * double(image.total()) / 8.0);
    imaging::RmzEncodeOptions o;
    o.maxBytes = budget;
    const imaging::RmzEncodeResult e = imaging::encodeRmz(imaging::toImageValues(image), o);
    r.encodeSeconds = e.seconds;
    r.vertices = e.vertices;
    const auto t0 = std::chrono::steady_clock::now();
    const imaging::RmzDecodeResult d = imaging::decodeRmz(e.bytes);
    r.decodeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    r.rmz = {double(e.bytes.size()) * 8.0 / double(image.total()), imaging::psnr(image, d.image), d.image};
    r.jpeg = bestOpenCv(image, ".jpg", cv::IMWRITE_JPEG_QUALITY, 1, 100, budget);
    r.webp = bestOpenCv(image, ".webp", cv::IMWRITE_WEBP_QUALITY, 1, 100, budget);
    r.j2k = bestOpenCv(image, ".jp2", cv::IMWRITE_JPEG2000_COMPRESSION_X1000, 1, 1000, budget);
    return r;
}

const cv::Scalar kColours[4] = {{40, 40, 220}, {0, 150, 0}, {200, 120, 0}, {150, 0, 150}};  // BGR
const char* kNames[4] = {"riemesh", "JPEG", "WebP", "JPEG 2000"};

void drawPanel(cv::Mat& canvas, cv::Rect box, const std::string& title, const std::vector<Row>& rows, double maxBpp) {
    double lo = 1e9, hi = -1e9;
    for (const Row& r : rows)
        for (const Point* p : {&r.rmz, &r.jpeg, &r.webp, &r.j2k})
            if (p->psnr > 0) lo = std::min(lo, p->psnr), hi = std::max(hi, p->psnr);
    lo = std::floor(lo / 2) * 2, hi = std::ceil(hi / 2) * 2 + 1;
    const cv::Rect plot(box.x + 40, box.y + 24, box.width - 50, box.height - 50);
    auto at = [&](double bpp, double psnr) {
        return cv::Point(plot.x + int(bpp / maxBpp * plot.width),
                         plot.y + plot.height - int((psnr - lo) / (hi - lo) * plot.height));
    };
    cv::rectangle(canvas, plot, {0, 0, 0});
    cv::putText(canvas, title, {box.x + 40, box.y + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
    const double tick = hi - lo <= 16 ? 2 : hi - lo <= 40 ? 5 : 10;
    lo = std::floor(lo / tick) * tick;
    for (double y = lo; y <= hi; y += tick) {
        cv::putText(canvas, std::to_string(int(y)), at(0, y) + cv::Point(-30, 4), cv::FONT_HERSHEY_SIMPLEX, 0.35,
                    {0, 0, 0});
        cv::line(canvas, at(0, y), at(0, y) + cv::Point(4, 0), {0, 0, 0});
    }
    for (const Row& r : rows) {
        cv::putText(canvas, cv::format("%.2g", r.bpp), at(r.bpp, lo) + cv::Point(-10, 14), cv::FONT_HERSHEY_SIMPLEX,
                    0.35, {0, 0, 0});
        cv::line(canvas, at(r.bpp, lo), at(r.bpp, lo) + cv::Point(0, -4), {0, 0, 0});
    }
    for (int c = 0; c < 4; ++c) {
        std::vector<cv::Point> line;
        for (const Row& r : rows) {
            const Point& p = c == 0 ? r.rmz : c == 1 ? r.jpeg : c == 2 ? r.webp : r.j2k;
            if (p.psnr > 0) line.push_back(at(p.bpp, p.psnr));
        }
        cv::polylines(canvas, line, false, kColours[c], 2, cv::LINE_AA);
        for (const cv::Point& q : line) cv::circle(canvas, q, 3, kColours[c], -1, cv::LINE_AA);
    }
}

void writePlot(const std::string& path, const std::vector<std::vector<Row>>& perImage, double maxBpp) {
    const int w = 300, h = 230, cols = std::min<int>(3, int(perImage.size()));
    const int rowsN = int((perImage.size() + 2) / 3);
    cv::Mat canvas(rowsN * h + 30, cols * w, CV_8UC3, cv::Scalar(255, 255, 255));
    for (std::size_t i = 0; i < perImage.size(); ++i)
        drawPanel(canvas, {int(i % 3) * w, int(i / 3) * h, w, h}, perImage[i].front().image + " (PSNR dB vs bpp)",
                  perImage[i], maxBpp * 1.05);
    for (int c = 0; c < 4; ++c) {
        const cv::Point at(20 + c * 120, rowsN * h + 18);
        cv::line(canvas, at, at + cv::Point(20, 0), kColours[c], 2);
        cv::putText(canvas, kNames[c], at + cv::Point(26, 4), cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1,
                    cv::LINE_AA);
    }
    cv::imwrite(path, canvas);
}

void writeSide(const std::string& path, const cv::Mat& original, const Row& r) {
    const int side = std::min({256, original.cols, original.rows});
    const cv::Rect crop((original.cols - side) / 2, (original.rows - side) / 4, side, side);
    std::vector<cv::Mat> tiles;
    const std::pair<const cv::Mat*, std::string> parts[] = {{&original, "original"},
                                                            {&r.rmz.picture, "riemesh " + cell(r.rmz) + " dB"},
                                                            {&r.webp.picture, "WebP " + cell(r.webp) + " dB"},
                                                            {&r.j2k.picture, "JPEG 2000 " + cell(r.j2k) + " dB"}};
    for (const auto& [m, label] : parts) {
        cv::Mat t(side + 22, side, CV_8UC3, cv::Scalar(255, 255, 255));
        if (!m->empty()) {
            cv::Mat c = (*m)(crop).clone();
            if (c.channels() == 1) cv::cvtColor(c, c, cv::COLOR_GRAY2BGR);
            c.copyTo(t(cv::Rect(0, 22, side, side)));
        }
        cv::putText(t, label, {4, 15}, cv::FONT_HERSHEY_SIMPLEX, 0.42, {0, 0, 0}, 1, cv::LINE_AA);
        tiles.push_back(t);
    }
    cv::Mat out;
    cv::hconcat(tiles, out);
    if (original.channels() == 1) cv::cvtColor(out, out, cv::COLOR_BGR2GRAY);  // a third of the file
    cv::imwrite(path, out);
}

}  // namespace

int main(int argc, char** argv) {
    std::string outDir;
    std::vector<double> rates{0.05, 0.1, 0.25, 0.5};
    std::vector<std::string> inputs;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) {
            outDir = argv[++i];
        } else if (a == "--bpp" && i + 1 < argc) {
            rates.clear();
            std::stringstream ss(argv[++i]);
            for (std::string t; std::getline(ss, t, ',');) rates.push_back(std::stod(t));
        } else {
            inputs.push_back(a);
        }
    }
    if (inputs.empty()) {
        std::fprintf(stderr, "usage: bench_codec [--out DIR] [--bpp 0.05,0.1,...] IMAGE...\n");
        return 2;
    }
    std::printf("| image | bpp | riemesh | JPEG | WebP | JPEG 2000 | riemesh vertices | encode s | decode ms |\n");
    std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    std::vector<std::vector<Row>> all;
    std::vector<cv::Mat> originals;
    for (const std::string& path : inputs) {
        cv::Mat im = cv::imread(path, cv::IMREAD_UNCHANGED);
        if (im.empty()) {
            std::fprintf(stderr, "bench_codec: cannot read %s\n", path.c_str());
            return 1;
        }
        if (im.channels() == 4) cv::cvtColor(im, im, cv::COLOR_BGRA2BGR);
        if (im.channels() == 3) {  // grey pictures stored as colour are measured as grey
            const imaging::ImageValues grey = imaging::greyIfNeutral(imaging::toImageValues(im));
            if (grey.channels == 1) im = imaging::toMat8(grey);
        }
        const std::string name = std::filesystem::path(path).stem().string() + (im.channels() == 3 ? " (colour)" : "");
        std::vector<Row> rows;
        for (double bpp : rates) {
            rows.push_back(measure(name, im, bpp));
            const Row& r = rows.back();
            std::printf("| %s | %.2f | %s | %s | %s | %s | %zu | %.2f | %.1f |\n", name.c_str(), bpp,
                        cell(r.rmz).c_str(), cell(r.jpeg).c_str(), cell(r.webp).c_str(), cell(r.j2k).c_str(),
                        r.vertices, r.encodeSeconds, r.decodeMs);
            std::fflush(stdout);
        }
        all.push_back(std::move(rows));
        originals.push_back(im);
    }
    if (!outDir.empty()) {
        writePlot(outDir + "/codec_rd.png", all, *std::max_element(rates.begin(), rates.end()));
        for (const Row& r : all.front())
            if (r.bpp == 0.1) writeSide(outDir + "/codec_side.png", originals.front(), r);
    }
    return 0;
}
