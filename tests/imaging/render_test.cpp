#include "riemesh/imaging/render.hpp"
#include "riemesh/imaging/approximation.hpp"
#include "riemesh/imaging/grid_mesh.hpp"
#include "riemesh/core/error.hpp"

#include <gtest/gtest.h>

using namespace riemesh;

TEST(Render, RampRenderedAtInputSize) {
    core::TriMesh m = imaging::rectangleGridMesh(30, 20, 4, 3);
    m.attributeCount = 3;
    for (const auto& p : m.vertices) {
        m.attributes.push_back(2.0 * p.x());
        m.attributes.push_back(3.0 * p.y());
        m.attributes.push_back(300.0);  // clamped to 255
    }
    const cv::Mat pic = imaging::renderMesh(m, 30, 20);
    ASSERT_EQ(pic.type(), CV_8UC3);
    ASSERT_EQ(pic.cols, 30);
    ASSERT_EQ(pic.rows, 20);
    for (int r = 0; r < 20; r += 3)
        for (int c = 0; c < 30; c += 4) {
            EXPECT_EQ(pic.at<cv::Vec3b>(r, c)[0], 2 * c);
            EXPECT_EQ(pic.at<cv::Vec3b>(r, c)[1], 3 * r);
            EXPECT_EQ(pic.at<cv::Vec3b>(r, c)[2], 255);
        }
}

TEST(Render, EightBitRenderingIsTheRoundedFloatRendering) {
    core::TriMesh m = imaging::rectangleGridMesh(23, 17, 5, 4);
    std::vector<double> values;
    for (std::size_t v = 0; v < m.vertices.size(); ++v)
        for (int k = 0; k < 3; ++k) values.push_back(double((v * 37 + std::size_t(k) * 91) % 300) - 20.0);
    const imaging::PixelMap map = imaging::rasterizeMesh(m, 23, 17);
    const cv::Mat direct = imaging::renderPiecewiseLinear8(m, map, values, 3);
    const cv::Mat viaFloat = imaging::toMat8(imaging::renderPiecewiseLinear(m, map, values, 3));
    ASSERT_EQ(direct.type(), viaFloat.type());
    EXPECT_EQ(cv::norm(direct, viaFloat, cv::NORM_INF), 0.0);
}

TEST(Render, FlatColoursAreMeanCornerValues) {
    core::TriMesh m;
    m.vertices = {{0, 0}, {1, 0}, {0, 1}};
    m.triangles = {{0, 1, 2}};
    const auto grey = imaging::flatTriangleColours(m, {0, 30, 60}, 1);
    EXPECT_EQ(grey[0], "#1e1e1e");
    const auto bgr = imaging::flatTriangleColours(m, {255, 0, 0, 255, 0, 0, 255, 0, 0}, 3);
    EXPECT_EQ(bgr[0], "#0000ff");
    EXPECT_THROW(imaging::renderPiecewiseLinear(m, imaging::rasterizeMesh(m, 2, 2), {1, 2}, 1), core::InputError);
}
