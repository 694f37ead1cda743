#include "riemesh/imaging/quality_picture.hpp"

#include "riemesh/core/error.hpp"

#include <gtest/gtest.h>

using namespace riemesh;

namespace {

core::QualityReport gridReport() {
    core::TriMesh m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m.vertices.push_back({double(c), double(r)});
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            const int v = r * 4 + c;
            m.triangles.push_back({v, v + 1, v + 5});
            m.triangles.push_back({v, v + 5, v + 4});
        }
    return core::measureQuality(m, nullptr);
}

}  // namespace

TEST(QualityPicture, DrawsSixPanelsWithBars) {
    imaging::QualityPictureOptions o;
    o.title = "grid";
    const cv::Mat img = imaging::renderQualityHistograms(gridReport(), o);
    ASSERT_EQ(img.type(), CV_8UC3);
    EXPECT_EQ(img.cols, 3 * o.panelWidthPx);
    EXPECT_EQ(img.rows, 2 * o.panelHeightPx + 28);
    // The q panel has one full-height bar (every triangle has q = 0.866): its colour is present.
    std::size_t bar = 0, band = 0;
    for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < img.cols; ++x) {
            const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
            bar += p == cv::Vec3b(180, 110, 50);
            band += p == cv::Vec3b(200, 235, 200);
        }
    EXPECT_GT(bar, std::size_t(o.panelHeightPx));
    EXPECT_GT(band, 100u);  // the target band of the edge-length panel (L = 1: edges 1 and sqrt 2)
}

TEST(QualityPicture, RejectsTinyPanels) {
    imaging::QualityPictureOptions o;
    o.panelWidthPx = 10;
    EXPECT_THROW(imaging::renderQualityHistograms(gridReport(), o), core::InputError);
}
