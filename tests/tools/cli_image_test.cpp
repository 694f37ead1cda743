// `riemesh image` and `riemesh metric`: default outputs, and bad input (exit 1, one clear line,
// no output files).
#include "run_cli.hpp"

#include "riemesh/core/mesh_io.hpp"
#include "riemesh/core/npy.hpp"
#include "riemesh/imaging/image_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <filesystem>
#include <fstream>
#include <string>

using riemesh::test::runCli;
using riemesh::test::scratchDir;
namespace fs = std::filesystem;

namespace {

/// Writes a binary PGM (P5, 8-bit) of w x h pixels: a tilted edge with a ramp, so the metric has structure.
void writePgm(const std::string& path, int w, int h) {
    std::ofstream f(path, std::ios::binary);
    f << "P5\n" << w << " " << h << "\n255\n";
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) f.put(char((c + 0.6 * r > 0.5 * w ? 180 : 40) + (r % 16)));
}

/// Names of the files in `dir`, sorted.
std::vector<std::string> filesIn(const std::string& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

/// PSNR (dB, peak 255) of two 8-bit images of the same size and channels, computed here.
double psnrOf(const cv::Mat& a, const cv::Mat& b) {
    EXPECT_EQ(a.size(), b.size());
    EXPECT_EQ(a.channels(), b.channels());
    EXPECT_EQ(a.depth(), CV_8U);
    EXPECT_EQ(b.depth(), CV_8U);
    double sum = 0;
    for (int r = 0; r < a.rows; ++r)
        for (int c = 0; c < a.cols * a.channels(); ++c) {
            const double d = double(a.ptr<std::uint8_t>(r)[c]) - double(b.ptr<std::uint8_t>(r)[c]);
            sum += d * d;
        }
    const double mse = sum / (double(a.total()) * a.channels());
    return 10 * std::log10(255.0 * 255.0 / mse);
}

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Occurrences of `needle` in `text`.
std::size_t countOf(const std::string& text, const std::string& needle) {
    std::size_t n = 0;
    for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
    return n;
}

std::size_t lineCount(const std::string& s) { return std::size_t(std::count(s.begin(), s.end(), '\n')); }

/// Runs a failing command in a directory holding only `keep`: exit 1, one line on stderr naming
/// `mention`, nothing written.
void expectCleanFailure(const std::string& args, const std::string& dir, const std::vector<std::string>& keep,
                        const std::string& mention) {
    const auto r = runCli(args, dir);
    EXPECT_EQ(r.status, 1) << args << "\n" << r.out << r.err;
    EXPECT_EQ(lineCount(r.err), 1u) << args << ":\n" << r.err;
    EXPECT_NE(r.err.find(mention), std::string::npos) << args << ":\n" << r.err;
    EXPECT_EQ(filesIn(dir), keep) << args;
}

}  // namespace

TEST(CliImage, DefaultsWriteSvgRenderingAndReportNextToTheInput) {
    const std::string d = scratchDir("cli_image");
    writePgm(d + "/edge.pgm", 48, 40);
    const auto r = runCli("image edge.pgm -n 60 -q", d);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("PSNR"), std::string::npos) << r.out;
    EXPECT_EQ(filesIn(d), (std::vector<std::string>{"edge.pgm", "edge.render.png", "edge.report.json", "edge.svg"}));
    const nlohmann::json j = nlohmann::json::parse(readText(d + "/edge.report.json"));
    // The rendering: the input's size, and the PSNR recomputed here from the written PNG
    // against the input matches the report (up to the rounding of the rendering to 8 bits).
    const cv::Mat input = riemesh::imaging::readImage(d + "/edge.pgm");
    const cv::Mat rendered = riemesh::imaging::readImage(d + "/edge.render.png");
    const double psnr = psnrOf(input, rendered);
    EXPECT_NEAR(psnr, j["psnrDb"].get<double>(), 0.05);
    EXPECT_GT(psnr, 20.0) << "60 vertices approximate a straight edge and a ramp well";
    // The SVG draws one filled polygon per triangle of the report, at most the vertex budget.
    const std::string svg = readText(d + "/edge.svg");
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
    EXPECT_EQ(countOf(svg, "<polygon "), j["triangles"].get<std::size_t>());
    EXPECT_LE(j["vertices"].get<std::size_t>(), 60u);
    EXPECT_GT(j["triangles"].get<std::size_t>(), j["vertices"].get<std::size_t>());
    fs::remove_all(d);
}

TEST(CliImage, OptimisationStepsKeepTheRectangleAndReportPsnr) {
    // --corner-angle 170 would make no boundary vertex a corner: the rectangle's corners stay anyway.
    const std::string d = scratchDir("cli_image_optimize");
    writePgm(d + "/edge.pgm", 64, 48);
    const auto r = runCli("image edge.pgm -n 200 -q --flips --odt 3 --corner-angle 170 --mesh m.msh", d);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("odt smoothing: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("(vertex values fitted again)"), std::string::npos) << r.out;
    const riemesh::core::TriMesh m = riemesh::core::readMesh(d + "/m.msh");
    ASSERT_TRUE(riemesh::core::checkMesh(m).ok()) << riemesh::core::checkMesh(m).summary();
    double area = 0;  // the triangles tile the pixel-centre rectangle [0, 63] x [0, 47]
    for (const auto& t : m.triangles)
        area += 0.5 * riemesh::core::orient2d(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
    EXPECT_NEAR(area, 63.0 * 47.0, 1e-6);
    for (const auto& p : m.vertices) {
        EXPECT_TRUE(p.x() >= 0 && p.x() <= 63 && p.y() >= 0 && p.y() <= 47) << p.transpose();
    }
    for (const riemesh::core::Point2& corner : {riemesh::core::Point2(0, 0), riemesh::core::Point2(63, 0),
                                                riemesh::core::Point2(63, 47), riemesh::core::Point2(0, 47)})
        EXPECT_NE(std::find(m.vertices.begin(), m.vertices.end(), corner), m.vertices.end()) << corner.transpose();
    std::ifstream in(d + "/edge.report.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    ASSERT_TRUE(j.contains("optimize"));
    EXPECT_EQ(j["optimize"]["steps"].size(), 2u);
    EXPECT_GT(j["optimize"]["psnrBeforeDb"].get<double>(), 10);
    EXPECT_DOUBLE_EQ(j["optimize"]["psnrAfterDb"].get<double>(), j["psnrDb"].get<double>());
    EXPECT_EQ(j["triangles"].get<std::size_t>(), m.triangles.size());
    EXPECT_EQ(runCli("image edge.pgm -n 200 -q --angles 20", d).status, 2);  // MIN,MAX
    // Names are the library's (imaging::parseFitMethod, parseImageMetricKind): one spelling, listed on error.
    const auto fit = runCli("image edge.pgm -n 200 -q --fit ls", d);
    EXPECT_EQ(fit.status, 2);
    EXPECT_NE(fit.err.find("fit 'ls' is unknown: expected l2 or interpolate"), std::string::npos) << fit.err;
    const auto kind = runCli("image edge.pgm -n 200 -q --metric hesian", d);
    EXPECT_EQ(kind.status, 2);
    EXPECT_NE(kind.err.find("expected euclidean, gradient, structure, hessian or curvature"), std::string::npos)
        << kind.err;
    fs::remove_all(d);
}

TEST(CliImage, QualityBestKeepsTheBudgetAndIsNotWorse) {
    const std::string d = scratchDir("cli_image_quality");
    writePgm(d + "/edge.pgm", 64, 48);
    ASSERT_EQ(runCli("image edge.pgm -n 60 -q --report fast.json", d).status, 0);
    const auto r = runCli("image edge.pgm -n 60 -q --quality best --report best.json", d);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("best quality"), std::string::npos) << r.out;
    const nlohmann::json fast = nlohmann::json::parse(readText(d + "/fast.json"));
    const nlohmann::json best = nlohmann::json::parse(readText(d + "/best.json"));
    EXPECT_EQ(fast["quality"], "fast");
    EXPECT_EQ(best["quality"], "best");
    EXPECT_EQ(best["vertices"].get<std::size_t>(), fast["vertices"].get<std::size_t>());
    EXPECT_GE(best["psnrDb"].get<double>(), fast["psnrDb"].get<double>());
    const auto bad = runCli("image edge.pgm -n 60 -q --quality medium", d);
    EXPECT_EQ(bad.status, 2);
    EXPECT_NE(bad.err.find("quality 'medium' is unknown: expected fast or best"), std::string::npos) << bad.err;
    fs::remove_all(d);
}

TEST(CliImage, OutdirReceivesTheDefaultOutputs) {
    const std::string d = scratchDir("cli_image");
    writePgm(d + "/edge.pgm", 32, 32);
    fs::create_directory(d + "/out");
    const auto r = runCli("image edge.pgm --density 5 --outdir out -q", d);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(filesIn(d + "/out"), (std::vector<std::string>{"edge.render.png", "edge.report.json", "edge.svg"}));
    fs::remove_all(d);
}

TEST(CliImage, BadInputExitsOneWithOneLineAndNoOutputs) {
    const std::string d = scratchDir("cli_image");
    writePgm(d + "/edge.pgm", 20, 10);
    writePgm(d + "/dot.pgm", 1, 1);
    { std::ofstream(d + "/text.png") << "this is not an image\n"; }
    const std::vector<std::string> keep{"dot.pgm", "edge.pgm", "text.png"};
    expectCleanFailure("image edge.pgm -n 201", d, keep, "vertex budget");
    expectCleanFailure("image edge.pgm -n 2", d, keep, "vertex budget");
    expectCleanFailure("image missing.png", d, keep, "missing.png");
    expectCleanFailure("image text.png", d, keep, "text.png");
    expectCleanFailure("image dot.pgm -n 3", d, keep, "dot.pgm");
    fs::remove_all(d);
}

TEST(CliMetric, WritesTheTensorArrayAndThePicture) {
    const std::string d = scratchDir("cli_metric");
    writePgm(d + "/edge.pgm", 30, 20);
    const auto r = runCli("metric edge.pgm --kind structure -o m.npy --png glyphs.png", d);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(filesIn(d), (std::vector<std::string>{"edge.pgm", "glyphs.png", "m.npy"}));
    // One SPD tensor (m11, m12, m22) per pixel; anisotropic at the tilted edge (columns 12..20 of
    // the middle row hold it), where the cheap direction runs along the edge (direction (-0.6, 1)).
    const riemesh::core::NpyArray a = riemesh::core::readNpy(d + "/m.npy");
    ASSERT_EQ(a.shape, (std::vector<std::size_t>{20, 30, 3}));
    double maxRatio = 0;
    for (std::size_t p = 0; p < 20 * 30; ++p) {
        const double m11 = a.values[3 * p], m12 = a.values[3 * p + 1], m22 = a.values[3 * p + 2];
        ASSERT_GT(m11, 0) << "pixel " << p;
        ASSERT_GT(m11 * m22 - m12 * m12, 0) << "pixel " << p;
        const double tr = m11 + m22, disc = std::sqrt(std::max(0.25 * tr * tr - (m11 * m22 - m12 * m12), 0.0));
        maxRatio = std::max(maxRatio, std::sqrt((0.5 * tr + disc) / (0.5 * tr - disc)));
    }
    EXPECT_GT(maxRatio, 2.0);
    const std::size_t edge = 10 * 30 + std::size_t(0.5 * 30 - 0.6 * 10);  // row 10, column 9: c + 0.6 r = 15
    const double m11 = a.values[3 * edge], m12 = a.values[3 * edge + 1], m22 = a.values[3 * edge + 2];
    const double along = m11 * 0.36 - 2 * 0.6 * m12 + m22, across = m11 + 2 * 0.6 * m12 + 0.36 * m22;  // v^T M v
    EXPECT_LT(along, across) << "the edge direction should be the cheap one";
    // The glyph picture is a real image with more than one colour.
    const cv::Mat glyphs = riemesh::imaging::readImage(d + "/glyphs.png");
    EXPECT_GT(glyphs.rows, 0);
    std::set<int> values;
    for (int r = 0; r < glyphs.rows; ++r)
        for (int c = 0; c < glyphs.cols * glyphs.channels(); ++c) values.insert(glyphs.ptr<std::uint8_t>(r)[c]);
    EXPECT_GT(values.size(), 2u);
    fs::remove_all(d);
}

TEST(CliMetric, BadInputExitsOneWithOneLineAndNoOutputs) {
    const std::string d = scratchDir("cli_metric");
    { std::ofstream(d + "/text.png") << "this is not an image\n"; }
    const std::vector<std::string> keep{"text.png"};
    expectCleanFailure("metric missing.png -o m.npy", d, keep, "missing.png");
    expectCleanFailure("metric text.png -o m.npy --png g.png", d, keep, "text.png");
    fs::remove_all(d);
}
