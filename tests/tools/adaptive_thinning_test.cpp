// The adaptive-thinning baseline of the image benchmark (tools/bench/adaptive_thinning.hpp):
// exact vertex count, Delaunay connectivity, every pixel covered, planes thinned to the corners.

#include "adaptive_thinning.hpp"

#include "riemesh/imaging/approximation.hpp"
#include "riemesh/imaging/pixel_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <utility>

using namespace riemesh;

namespace {

imaging::ImageValues makeImage(int w, int h, int ch, auto f) {
    imaging::ImageValues v;
    v.width = w, v.height = h, v.channels = ch;
    v.data.resize(std::size_t(w) * std::size_t(h) * std::size_t(ch));
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c)
            for (int k = 0; k < ch; ++k) v.at(r, c, k) = float(f(r, c, k));
    return v;
}

/// A disc, a ramp and a ripple: every kind of removal cost.
imaging::ImageValues scene(int w, int h, int ch) {
    return makeImage(w, h, ch, [](int r, int c, int k) {
        const double disc = std::hypot(c - 9.0, r - 8.0) < 5.5 ? 180.0 : 40.0;
        return disc + 2.0 * c + 30.0 * std::sin(0.7 * r + 0.3 * k);
    });
}

/// Exact in-circle test on integer coordinates: d strictly inside the circle of ccw (a, b, c).
bool strictlyInside(const core::Point2& a, const core::Point2& b, const core::Point2& c, const core::Point2& d) {
    const auto I = [](double x) { return std::int64_t(std::llround(x)); };
    const std::int64_t ax = I(a.x() - d.x()), ay = I(a.y() - d.y()), bx = I(b.x() - d.x()), by = I(b.y() - d.y());
    const std::int64_t cx = I(c.x() - d.x()), cy = I(c.y() - d.y());
    return (ax * ax + ay * ay) * (bx * cy - by * cx) - (bx * bx + by * by) * (ax * cy - ay * cx) +
               (cx * cx + cy * cy) * (ax * by - ay * bx) >
           0;
}

void expectDelaunay(const core::TriMesh& m) {
    std::map<std::pair<int, int>, int> opposite;  // directed edge -> far corner
    for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k) opposite[{t[k], t[(k + 1) % 3]}] = t[(k + 2) % 3];
    int interior = 0;
    for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k) {
            const auto it = opposite.find({t[(k + 1) % 3], t[k]});
            if (it == opposite.end()) continue;
            ++interior;
            EXPECT_FALSE(strictlyInside(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[it->second]))
                << "edge " << t[k] << "-" << t[(k + 1) % 3] << " is not locally Delaunay";
        }
    EXPECT_GT(interior, 0);
}

void expectCoversEveryPixel(const core::TriMesh& m, int w, int h) {
    const core::MeshCheck check = core::checkMesh(m);
    EXPECT_TRUE(check.ok()) << check.summary();
    double area = 0;
    for (const auto& t : m.triangles) {
        const double a = core::orient2d(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
        EXPECT_GT(a, 0);
        area += a / 2;
    }
    EXPECT_DOUBLE_EQ(area, double(w - 1) * double(h - 1));
    EXPECT_EQ(imaging::rasterizeMesh(m, w, h).uncovered, 0u);
}

}  // namespace

TEST(AdaptiveThinning, KeepsExactlyTheRequestedVerticesDelaunayAndCovering) {
    for (int ch : {1, 3}) {
        const auto img = scene(23, 19, ch);
        for (std::size_t n : {4u, 5u, 37u, 120u, 436u}) {
            const core::TriMesh m = bench::adaptiveThinningMesh(img, n);
            EXPECT_EQ(m.vertexCount(), n) << ch << " channels";
            for (const core::Point2& corner :
                 {core::Point2(0, 0), core::Point2(22, 0), core::Point2(0, 18), core::Point2(22, 18)})
                EXPECT_NE(std::find(m.vertices.begin(), m.vertices.end(), corner), m.vertices.end());
            expectDelaunay(m);
            expectCoversEveryPixel(m, img.width, img.height);
        }
    }
}

TEST(AdaptiveThinning, ThinsAPlaneToItsCornersWithoutError) {
    const auto img = makeImage(17, 12, 1, [](int r, int c, int) { return 20.0 + 3.0 * c + 5.0 * r; });
    const core::TriMesh m = bench::adaptiveThinningMesh(img, 4);
    ASSERT_EQ(m.vertexCount(), 4u);
    const auto map = imaging::rasterizeMesh(m, img.width, img.height);
    EXPECT_LT(imaging::fitVertexValues(m, map, img).mse, 1e-8);
}
