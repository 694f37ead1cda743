#include "riemesh/imaging/quality_picture.hpp"

#include "riemesh/core/error.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace riemesh::imaging {

namespace {

const cv::Scalar kInk(40, 40, 40), kBar(180, 110, 50), kBand(200, 235, 200), kGrid(225, 225, 225);

std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.4, int align = 0) {
    int base = 0;
    const cv::Size size = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
    at.x -= align * size.width / 2;  // 0 left, 1 centred, 2 right-aligned
    cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, kInk, 1, cv::LINE_AA);
}

struct Panel {
    const char* name;
    const core::Distribution* d;
    double bandLo = 0, bandHi = 0;  ///< shaded x range (bandLo == bandHi: none)
};

/// Draws one histogram into the panel rectangle r of img.
void drawPanel(cv::Mat& img, const cv::Rect& r, const Panel& p) {
    const core::Distribution& d = *p.d;
    const int left = r.x + 44, right = r.x + r.width - 12, top = r.y + 30, bottom = r.y + r.height - 30;
    text(img, std::string(p.name) + ": min " + fmt(d.min) + "  mean " + fmt(d.mean) + "  max " + fmt(d.max),
         {r.x + 8, r.y + 18}, 0.4);
    const double lo = d.histLo, hi = d.histHi > d.histLo ? d.histHi : d.histLo + 1;
    auto xAt = [&](double v) { return left + int(std::lround((v - lo) / (hi - lo) * (right - left))); };
    if (p.bandHi > p.bandLo) {
        const int x0 = std::clamp(xAt(p.bandLo), left, right), x1 = std::clamp(xAt(p.bandHi), left, right);
        if (x1 > x0) cv::rectangle(img, {x0, top}, {x1, bottom}, kBand, cv::FILLED);
    }
    std::size_t peak = 1;
    for (std::size_t c : d.histogram) peak = std::max(peak, c);
    for (int k = 1; k <= 4; ++k) {
        const int y = bottom - (bottom - top) * k / 4;
        cv::line(img, {left, y}, {right, y}, kGrid, 1);
    }
    const std::size_t bins = d.histogram.size();
    for (std::size_t b = 0; b < bins; ++b) {
        const int x0 = left + int(double(b) / double(bins) * (right - left));
        const int x1 = left + int(double(b + 1) / double(bins) * (right - left));
        const int h = int(std::lround(double(d.histogram[b]) / double(peak) * (bottom - top)));
        if (h > 0) cv::rectangle(img, {x0 + 1, bottom - h}, {std::max(x0 + 1, x1 - 1), bottom}, kBar, cv::FILLED);
    }
    cv::line(img, {left, bottom}, {right, bottom}, kInk, 1);
    cv::line(img, {left, top}, {left, bottom}, kInk, 1);
    text(img, std::to_string(peak), {left - 4 - 7 * int(std::to_string(peak).size()), top + 4}, 0.35);
    text(img, "0", {left - 12, bottom + 4}, 0.35);
    text(img, fmt(lo), {left, bottom + 16}, 0.38, 0);
    text(img, fmt(0.5 * (lo + hi)), {(left + right) / 2, bottom + 16}, 0.38, 1);
    text(img, fmt(hi), {right, bottom + 16}, 0.38, 2);
}

}  // namespace

cv::Mat renderQualityHistograms(const core::QualityReport& q, const QualityPictureOptions& o) {
    if (o.panelWidthPx < 160 || o.panelHeightPx < 120)
        throw core::InputError("quality picture: panels must be at least 160 x 120 pixels, got " +
                               std::to_string(o.panelWidthPx) + " x " + std::to_string(o.panelHeightPx));
    const int titleH = o.title.empty() ? 0 : 28;
    cv::Mat img(2 * o.panelHeightPx + titleH, 3 * o.panelWidthPx, CV_8UC3, cv::Scalar(255, 255, 255));
    if (!o.title.empty()) text(img, o.title, {10, 20}, 0.5);
    const double l = o.targetLength;
    const Panel panels[6] = {
        {"q", &q.q},
        {"min angle", &q.minAngleDeg},
        {"max angle", &q.maxAngleDeg},
        {"edge length", &q.edgeLength, l / std::sqrt(2.0), l * std::sqrt(2.0)},
        {"radius/edge", &q.radiusEdge},
        {"valence", &q.valence},
    };
    for (int i = 0; i < 6; ++i) {
        const cv::Rect r((i % 3) * o.panelWidthPx, titleH + (i / 3) * o.panelHeightPx, o.panelWidthPx, o.panelHeightPx);
        drawPanel(img, r, panels[i]);
    }
    return img;
}

}  // namespace riemesh::imaging
