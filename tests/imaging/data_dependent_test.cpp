#include "riemesh/imaging/data_dependent.hpp"
#include "riemesh/imaging/grid_mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace riemesh;

namespace {
/// A grey width x height image with value f(column, row).
template <class F>
imaging::ImageValues greyImage(int width, int height, F f) {
    imaging::ImageValues img;
    img.width = width, img.height = height, img.channels = 1;
    img.data.resize(std::size_t(width * height));
    for (int r = 0; r < height; ++r)
        for (int c = 0; c < width; ++c) img.at(r, c, 0) = float(f(c, r));
    return img;
}
}  // namespace

TEST(DataDependent, FlipsAndInsertionLowerTheErrorAndKeepTheMeshValid) {
    imaging::ImageValues img;
    img.width = 64, img.height = 64, img.channels = 1;
    img.data.resize(64 * 64);
    for (int r = 0; r < 64; ++r)
        for (int c = 0; c < 64; ++c) img.at(r, c, 0) = (c + 0.7 * r > 50) ? 200.f : 40.f;  // a tilted edge
    const core::TriMesh grid = imaging::rectangleGridMesh(64, 64, 8, 8);
    imaging::DataDependentOptions flipsOnly;
    const auto a = imaging::improveForImage(grid, img, flipsOnly);
    EXPECT_GT(a.flips, 0u);
    EXPECT_LT(a.fit.mse, a.mseHistory.front());
    for (std::size_t i = 1; i < a.mseHistory.size(); ++i) EXPECT_LE(a.mseHistory[i], a.mseHistory[i - 1] * 1.05);
    EXPECT_TRUE(core::checkMesh(a.mesh).ok()) << core::checkMesh(a.mesh).summary();
    imaging::DataDependentOptions insert = flipsOnly;
    insert.insertVertices = 40;
    const auto b = imaging::improveForImage(grid, img, insert);
    EXPECT_EQ(b.inserted, 40u);
    EXPECT_EQ(b.mesh.vertexCount(), 64u + 40u);
    EXPECT_LT(b.fit.mse, a.fit.mse);
    EXPECT_TRUE(core::checkMesh(b.mesh).ok());
    double area = 0;
    for (std::size_t t = 0; t < b.mesh.triangleCount(); ++t) area += 0.5 * b.mesh.doubleArea(t);
    EXPECT_NEAR(area, 63.0 * 63.0, 1e-6);
}

// The improvement's own fit (conjugate gradients on the pixel lists) reaches the direct
// solver's least-squares optimum.
TEST(DataDependent, IterativeFitMatchesTheDirectSolve) {
    imaging::ImageValues img;
    img.width = 48, img.height = 40, img.channels = 3;
    img.data.resize(48 * 40 * 3);
    for (int r = 0; r < 40; ++r)
        for (int c = 0; c < 48; ++c)
            for (int k = 0; k < 3; ++k) img.at(r, c, k) = float((c * c + 3 * r * (k + 1) + 17 * ((r * c) % 7)) % 256);
    const core::TriMesh grid = imaging::rectangleGridMesh(48, 40, 7, 6);
    imaging::DataDependentOptions o;
    o.flipRounds = 0;
    const auto r = imaging::improveForImage(grid, img, o);
    const imaging::FitResult direct = imaging::fitVertexValues(grid, imaging::rasterizeMesh(grid, 48, 40), img);
    EXPECT_NEAR(r.mseHistory.front(), direct.mse, 1e-9 * direct.mse);
    EXPECT_NEAR(r.fit.mse, direct.mse, 1e-9 * direct.mse);
    ASSERT_EQ(r.fit.values.size(), direct.values.size());
    for (std::size_t i = 0; i < direct.values.size(); ++i) EXPECT_NEAR(r.fit.values[i], direct.values[i], 1e-3);
}

TEST(DataDependent, NoRoundsKeepsTheMesh) {
    imaging::ImageValues img;
    img.width = 20, img.height = 20, img.channels = 3;
    img.data.assign(20 * 20 * 3, 77.f);
    const core::TriMesh grid = imaging::rectangleGridMesh(20, 20, 4, 4);
    imaging::DataDependentOptions o;
    o.flipRounds = 0;
    const auto r = imaging::improveForImage(grid, img, o);
    EXPECT_EQ(r.stop, imaging::DataDependentStop::NoFlips);
    EXPECT_EQ(r.mesh.triangles, grid.triangles);
    EXPECT_LT(r.fit.mse, 1e-8);
}

namespace {
/// The result's map holds every pixel in exactly one triangle, a counter-clockwise one that
/// contains it, and its error is the direct sum over the pixels (all channels).
void expectPixelsInsideAndErrorExact(const imaging::DataDependentResult& b, const imaging::ImageValues& img) {
    const int w = img.width, h = img.height, ch = img.channels;
    ASSERT_EQ(b.map.triangle.size(), std::size_t(w * h));
    double sse = 0;
    std::size_t covered = 0;
    auto orient = [](const core::Point2& a, const core::Point2& u, const core::Point2& v) {
        return (u.x() - a.x()) * (v.y() - a.y()) - (u.y() - a.y()) * (v.x() - a.x());
    };
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) {
            const int t = b.map.triangle[std::size_t(r * w + c)];
            ASSERT_GE(t, 0) << "pixel " << c << ", " << r << " lost";
            const auto& tr = b.mesh.triangles[std::size_t(t)];
            const core::Point2 &p0 = b.mesh.vertices[tr[0]], &p1 = b.mesh.vertices[tr[1]], &p2 = b.mesh.vertices[tr[2]];
            const core::Point2 q(c, r);
            const double d = orient(p0, p1, p2);
            ASSERT_GT(d, 0) << "triangle " << t << " not counter-clockwise";
            const double w1 = orient(p0, q, p2) / d, w2 = orient(p0, p1, q) / d, w0 = 1 - w1 - w2;
            EXPECT_GE(std::min({w0, w1, w2}), -1e-9) << "pixel " << c << ", " << r << " outside its triangle";
            for (int k = 0; k < ch; ++k) {
                const double f = w0 * b.fit.values[std::size_t(tr[0] * ch + k)] +
                                 w1 * b.fit.values[std::size_t(tr[1] * ch + k)] +
                                 w2 * b.fit.values[std::size_t(tr[2] * ch + k)];
                sse += (f - img.at(r, c, k)) * (f - img.at(r, c, k));
            }
            ++covered;
        }
    std::size_t listed = 0;  // each pixel in exactly one triangle's list
    for (std::size_t t = 0; t + 1 < b.map.start.size(); ++t) listed += b.map.pixelsOf(t);
    EXPECT_EQ(listed, covered);
    EXPECT_EQ(b.fit.pixels, covered);
    const double mse = sse / double(covered * std::size_t(ch));
    EXPECT_NEAR(b.fit.mse, mse, 1e-9 * (1 + mse));
}
}  // namespace

TEST(DataDependent, RelocatedPixelListsAndErrorsMatchTheMovedMesh) {
    // moves update pixel lists and moments from the pixels in the triangles the moving edges
    // sweep, without a pass over the star: every pixel must still sit in a triangle that contains
    // it, and the error must be the direct sum
    const auto img = greyImage(48, 40, [](int c, int r) {
        return 10 + 2 * r + 40 * std::sin(0.3 * c) * std::cos(0.2 * r) + ((c > r + 5) ? 70 : 0);
    });
    imaging::DataDependentOptions o;
    o.flipRounds = 2;
    o.relocationPasses = 4;
    o.relocationStepPx = 1.5;
    const auto b = imaging::improveForImage(imaging::rectangleGridMesh(48, 40, 6, 5), img, o);
    ASSERT_GT(b.moves, 10u);
    expectPixelsInsideAndErrorExact(b, img);
}

TEST(DataDependent, LongColourMovesKeepEveryPixelInItsTriangle) {
    // steps of up to 4 pixels on a colour image with insertion: the swept triangles are long
    // and pass over many pixels, some exactly on the edges of the integer-placed vertices
    imaging::ImageValues img;
    img.width = 57, img.height = 43, img.channels = 3;
    img.data.resize(std::size_t(57 * 43 * 3));
    for (int r = 0; r < 43; ++r)
        for (int c = 0; c < 57; ++c)
            for (int k = 0; k < 3; ++k)
                img.at(r, c, k) = float(30 + 60 * k + 50 * std::sin(0.21 * c + k) * std::cos(0.17 * r) +
                                        ((c - 2 * k > 0.8 * r + 9) ? 80 : 0));
    imaging::DataDependentOptions o;
    o.flipRounds = 3;
    o.insertVertices = 25;
    o.relocationPasses = 6;
    o.relocationStepPx = 4;
    const auto b = imaging::improveForImage(imaging::rectangleGridMesh(57, 43, 5, 4), img, o);
    ASSERT_GT(b.moves, 20u);
    EXPECT_TRUE(core::checkMesh(b.mesh).ok()) << core::checkMesh(b.mesh).summary();
    expectPixelsInsideAndErrorExact(b, img);
}

TEST(DataDependent, RelocationLowersTheErrorAndKeepsTheRectangle) {
    const auto img = greyImage(
        48, 40, [](int c, int r) { return 20 + 3 * c + 0.05 * (c - 24) * (r - 20) + ((c + 0.5 * r > 30) ? 90 : 0); });
    const core::TriMesh grid = imaging::rectangleGridMesh(48, 40, 7, 6);
    imaging::DataDependentOptions still;
    still.flipRounds = 2;
    imaging::DataDependentOptions moving = still;
    moving.relocationPasses = 3;
    const auto a = imaging::improveForImage(grid, img, still);
    const auto b = imaging::improveForImage(grid, img, moving);
    EXPECT_EQ(a.moves, 0u);
    EXPECT_GT(b.moves, 0u);
    EXPECT_LT(b.fit.mse, a.fit.mse);
    EXPECT_TRUE(core::checkMesh(b.mesh).ok()) << core::checkMesh(b.mesh).summary();
    EXPECT_EQ(b.mesh.vertexCount(), grid.vertexCount());
    double area = 0;
    for (std::size_t t = 0; t < b.mesh.triangleCount(); ++t) area += 0.5 * b.mesh.doubleArea(t);
    EXPECT_NEAR(area, 47.0 * 39.0, 1e-6);
    for (std::size_t v = 0; v < grid.vertexCount(); ++v) {
        const core::Point2 p = grid.vertices[v], q = b.mesh.vertices[v];
        const bool onX = p.x() == 0 || p.x() == 47, onY = p.y() == 0 || p.y() == 39;
        // side vertices slide along their side, corners stay
        if (onX) {
            EXPECT_EQ(q.x(), p.x());
        }
        if (onY) {
            EXPECT_EQ(q.y(), p.y());
        }
    }
}
