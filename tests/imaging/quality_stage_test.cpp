// ImageQuality::Best (image_approximation.hpp, the exchange cycles of imaging/src/quality_stage.hpp):
// the budget is kept exactly, the mesh stays valid and covers every pixel, the least-squares fit
// is optimal for the final mesh, and Best is never below Fast.

#include "riemesh/imaging/image_approximation.hpp"
#include "riemesh/imaging/image_io.hpp"
#include "riemesh/imaging/pixel_map.hpp"

#include "image_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace riemesh;

namespace {

using riemesh::test::makeImage;

/// A disc, a ramp and a ripple on `ch` channels.
imaging::ImageValues scene(int w, int h, int ch) {
    return makeImage(w, h, ch, [w, h](int r, int c, int k) {
        const double disc = std::hypot(c - 0.4 * w, r - 0.5 * h) < 0.25 * h ? 200.0 : 40.0;
        return std::clamp(disc + 0.8 * c + 25.0 * std::sin(0.35 * r + 0.2 * c + 0.5 * k), 0.0, 255.0);
    });
}

/// A 96 x 96 crop of the bundled photograph.
imaging::ImageValues cameraCrop() {
    const cv::Mat m = imaging::readImage(RIEMESH_SOURCE_DIR "/samples/camera.png");
    return imaging::toImageValues(m(cv::Rect(200, 120, 96, 96)).clone());
}

imaging::ImageApproximationResult run(const imaging::ImageValues& img, std::size_t n, imaging::ImageQuality q) {
    imaging::ImageApproximationOptions o;
    o.vertices = n;
    o.quality = q;
    o.threads = 1;
    return imaging::approximateImage(img, o);
}

/// Largest entry of the gradient of the fit's objective (squared error over the pixels plus the
/// Tikhonov term of approximation.hpp) with respect to the vertex values, relative to the
/// largest entry of A^T I.
double relativeGradient(const core::TriMesh& m, const imaging::ImageValues& img) {
    const imaging::PixelMap map = imaging::rasterizeMesh(m, img.width, img.height);
    const std::size_t ch = std::size_t(img.channels), nv = m.vertexCount();
    std::vector<double> g(nv * ch, 0.0), b(nv * ch, 0.0), diag(nv, 0.0);
    for (std::size_t p = 0; p < map.pixelCount(); ++p) {
        const int t = map.triangle[p];
        if (t < 0) continue;
        const auto& tri = m.triangles[std::size_t(t)];
        const auto& w = map.weights[p];
        for (std::size_t k = 0; k < ch; ++k) {
            double f = 0;
            for (int j = 0; j < 3; ++j) f += double(w[j]) * m.attributes[std::size_t(tri[j]) * ch + k];
            const double e = f - img.data[p * ch + k];
            for (int j = 0; j < 3; ++j) {
                g[std::size_t(tri[j]) * ch + k] += double(w[j]) * e;
                b[std::size_t(tri[j]) * ch + k] += double(w[j]) * img.data[p * ch + k];
            }
        }
        for (int j = 0; j < 3; ++j) diag[std::size_t(tri[j])] += double(w[j]) * double(w[j]);
    }
    double meanDiag = 0;
    for (double d : diag) meanDiag += d / double(nv);
    const double lambda = imaging::FitOptions{}.regularisation * meanDiag;
    double gMax = 0, bMax = 0;
    for (std::size_t v = 0; v < nv; ++v)
        for (std::size_t k = 0; k < ch; ++k) {
            const double interp = imaging::sampleBilinear(img, m.vertices[v].x(), m.vertices[v].y(), int(k));
            gMax = std::max(gMax, std::abs(g[v * ch + k] + lambda * (m.attributes[v * ch + k] - interp)));
            bMax = std::max(bMax, std::abs(b[v * ch + k]));
        }
    return gMax / bMax;
}

}  // namespace

TEST(QualityStage, BestKeepsTheBudgetAndCoversEveryPixel) {
    const auto img = scene(64, 48, 1);
    const auto r = run(img, 120, imaging::ImageQuality::Best);
    EXPECT_EQ(r.mesh.vertexCount(), 120u);
    const core::MeshCheck check = core::checkMesh(r.mesh);
    EXPECT_TRUE(check.ok()) << check.summary();
    EXPECT_EQ(imaging::rasterizeMesh(r.mesh, img.width, img.height).uncovered, 0u);
    for (const core::Point2& corner :
         {core::Point2(0, 0), core::Point2(63, 0), core::Point2(0, 47), core::Point2(63, 47)})
        EXPECT_NE(std::find(r.mesh.vertices.begin(), r.mesh.vertices.end(), corner), r.mesh.vertices.end());
    EXPECT_GE(r.exchangeCycles, 1);  // this scene has error to exchange
}

TEST(QualityStage, LeastSquaresFitIsOptimalForTheFinalMesh) {
    for (int ch : {1, 3}) {
        const auto img = scene(56, 40, ch);
        for (auto q : {imaging::ImageQuality::Fast, imaging::ImageQuality::Best}) {
            auto r = run(img, 90, q);
            EXPECT_LT(relativeGradient(r.mesh, img), 1e-5) << ch << " channels, " << imaging::toString(q);
            // the check has teeth: values moved off the optimum show a gradient
            for (double& a : r.mesh.attributes) a += 0.5;
            EXPECT_GT(relativeGradient(r.mesh, img), 1e-4);
        }
    }
}

TEST(QualityStage, BestIsNeverBelowFast) {
    struct Case {
        std::string name;
        imaging::ImageValues img;
    };
    const std::vector<Case> cases = {
        {"grey scene", scene(64, 48, 1)}, {"colour scene", scene(48, 40, 3)}, {"camera crop", cameraCrop()}};
    for (const Case& c : cases)
        for (double density : {0.02, 0.05}) {
            const auto n = std::size_t(std::lround(density * double(c.img.pixelCount())));
            const double fast = run(c.img, n, imaging::ImageQuality::Fast).psnr;
            const double best = run(c.img, n, imaging::ImageQuality::Best).psnr;
            EXPECT_GE(best, fast) << c.name << " at " << n << " vertices";
        }
}

TEST(QualityStage, NamesRoundTrip) {
    for (auto q : {imaging::ImageQuality::Fast, imaging::ImageQuality::Best})
        EXPECT_EQ(imaging::parseImageQuality(imaging::toString(q)), q);
    EXPECT_THROW(imaging::parseImageQuality("medium"), core::InputError);
}
