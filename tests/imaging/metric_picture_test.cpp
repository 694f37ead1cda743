#include "riemesh/imaging/metric_picture.hpp"
#include "riemesh/core/error.hpp"

#include <gtest/gtest.h>

using namespace riemesh;

TEST(MetricPicture, GlyphsDrawnOverTheImage) {
    core::GridGeometry g;
    g.width = 64, g.height = 32;
    const auto metric = core::MetricField::fromSizes(g, 8, 1, 0);  // anisotropy 8: red glyphs
    cv::Mat bg(32, 64, CV_8UC1, cv::Scalar(128));
    imaging::MetricPictureOptions o;
    o.longSidePx = 256;
    o.glyphSpacingPx = 16;
    const cv::Mat pic = imaging::renderMetricGlyphs(metric, bg, o);
    ASSERT_EQ(pic.type(), CV_8UC3);
    EXPECT_EQ(pic.cols, 256);
    EXPECT_EQ(pic.rows, 128);
    int red = 0;
    for (int r = 0; r < pic.rows; ++r)
        for (int c = 0; c < pic.cols; ++c) {
            const auto p = pic.at<cv::Vec3b>(r, c);
            red += p[2] > 200 && p[0] < 80;
        }
    EXPECT_GT(red, 50);
    EXPECT_THROW(imaging::renderMetricGlyphs(metric, cv::Mat(10, 10, CV_8UC1), o), core::InputError);
}
