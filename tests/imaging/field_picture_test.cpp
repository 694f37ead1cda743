#include "riemesh/imaging/field_picture.hpp"
#include "riemesh/core/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace riemesh;

namespace {
core::GridGeometry geom(int w, int h) {
    core::GridGeometry g;
    g.width = w;
    g.height = h;
    return g;
}
}  // namespace

TEST(FieldPicture, SizeColoursAndUnreachable) {
    const core::GridGeometry g = geom(40, 20);
    core::Grid2<double> f(g);
    for (int r = 0; r < g.height; ++r)
        for (int c = 0; c < g.width; ++c) f(r, c) = c < 30 ? double(c) : std::numeric_limits<double>::infinity();
    imaging::FieldPictureOptions o;
    o.longSidePx = 400;
    o.isoLines = 0;
    const cv::Mat img = imaging::renderField(f, nullptr, {}, o);
    ASSERT_EQ(img.cols, 400);
    ASSERT_EQ(img.rows, 200);
    ASSERT_EQ(img.type(), CV_8UC3);
    // Unreachable nodes are dark grey; small and large values get different colours.
    EXPECT_EQ(img.at<cv::Vec3b>(100, 390), cv::Vec3b(60, 60, 60));
    EXPECT_NE(img.at<cv::Vec3b>(100, 5), img.at<cv::Vec3b>(100, 280));
}

TEST(FieldPicture, LabelBoundariesAndIsoLines) {
    const core::GridGeometry g = geom(20, 20);
    core::Grid2<double> f(g);
    core::Grid2<std::int32_t> l(g);
    for (int r = 0; r < 20; ++r)
        for (int c = 0; c < 20; ++c) {
            f(r, c) = std::abs(c - 9.5);
            l(r, c) = c < 10 ? 0 : 1;
        }
    imaging::FieldPictureOptions o;
    o.longSidePx = 200;
    o.isoLines = 4;
    imaging::FieldOverlay ov;
    ov.points = {{2, 2}};
    const cv::Mat img = imaging::renderField(f, &l, ov, o);
    // The boundary between cells 0 and 1 lies between columns 9 and 10: pixel ~100 is white.
    int white = 0;
    for (int px = 95; px <= 105; ++px) white += img.at<cv::Vec3b>(150, px) == cv::Vec3b(255, 255, 255);
    EXPECT_GE(white, 1);
    // Iso-lines exist somewhere in the left cell.
    int dark = 0;
    for (int px = 0; px < 95; ++px) dark += img.at<cv::Vec3b>(150, px) == cv::Vec3b(30, 30, 30);
    EXPECT_GE(dark, 2);
    // The marker at (2, 2) is black at its centre (pixel (25, 25) at scale 10).
    EXPECT_EQ(img.at<cv::Vec3b>(25, 25), cv::Vec3b(0, 0, 0));
}

TEST(FieldPicture, YUpMirrorsTheRows) {
    const core::GridGeometry g = geom(10, 20);
    core::Grid2<double> f(g);
    for (int r = 0; r < g.height; ++r)
        for (int c = 0; c < g.width; ++c) f(r, c) = r < 5 ? std::numeric_limits<double>::infinity() : double(r);
    imaging::FieldPictureOptions o;
    o.longSidePx = 200;
    o.isoLines = 0;
    imaging::FieldOverlay ov;
    ov.points = {{2, 17}};
    const cv::Mat down = imaging::renderField(f, nullptr, ov, o);
    o.yUp = true;
    const cv::Mat up = imaging::renderField(f, nullptr, ov, o);
    // Rows y < 5 (unreachable, grey) are at the top of the y-down picture, at the bottom of the y-up one.
    EXPECT_EQ(down.at<cv::Vec3b>(5, 50), cv::Vec3b(60, 60, 60));
    EXPECT_EQ(up.at<cv::Vec3b>(194, 50), cv::Vec3b(60, 60, 60));
    EXPECT_NE(up.at<cv::Vec3b>(5, 50), cv::Vec3b(60, 60, 60));
    // The marker at y = 17 is near the bottom going down, near the top going up.
    EXPECT_EQ(down.at<cv::Vec3b>(175, 25), cv::Vec3b(0, 0, 0));
    EXPECT_EQ(up.at<cv::Vec3b>(24, 25), cv::Vec3b(0, 0, 0));
    for (int py = 0; py < down.rows; ++py)
        ASSERT_EQ(cv::norm(down.row(py), up.row(down.rows - 1 - py), cv::NORM_INF), 0) << "row " << py;
}

TEST(FieldPicture, MismatchedLabelsThrow) {
    core::Grid2<double> f(geom(4, 4), 1.0);
    core::Grid2<std::int32_t> l(geom(5, 4), 0);
    EXPECT_THROW(imaging::renderField(f, &l), core::InputError);
}
