// Tests of geodesic_lloyd.hpp: energy never increases, constraints hold, step-wise = one-shot.

#include "riemesh/refine/geodesic_lloyd.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/refine/conforming_triangulation.hpp"
#include "riemesh/refine/delaunay_refinement.hpp"

#include "domain_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>

using namespace riemesh;
using namespace dtest;

namespace {

struct LloydCase {
    Domain dom;
    refine::DomainCanvas cv;
    std::vector<refine::MeshPoint> points;
};

LloydCase refined(const char* name, const MetricField* metric, double size) {
    LloydCase s{load(name), {}, {}};
    refine::CanvasOptions co;
    co.targetEdge = size;
    s.cv = refine::makeDomainCanvas(s.dom, metric, co);
    refine::RefinementOptions o;
    o.maxCircumradius = size / std::sqrt(3.0);
    s.points = refine::refineDomain(s.dom, s.cv, o).points;
    return s;
}

/// Centroid of each point's Euclidean Voronoi cell within the domain, by brute force on a grid
/// of step h (the geodesic centre of a cell for the Euclidean metric, away from the holes).
std::vector<Point2> euclideanCellCentroids(const Domain& dom, const std::vector<refine::MeshPoint>& pts, double h) {
    std::vector<Point2> sum(pts.size(), Point2(0, 0));
    std::vector<double> count(pts.size(), 0);
    const auto box = dom.bounds();
    for (double y = box.min.y() + 0.5 * h; y < box.max.y(); y += h)
        for (double x = box.min.x() + 0.5 * h; x < box.max.x(); x += h) {
            const Point2 p(x, y);
            if (!dom.contains(p)) continue;
            std::size_t best = 0;
            double bestD = std::numeric_limits<double>::infinity();
            for (std::size_t i = 0; i < pts.size(); ++i) {
                const double d = (pts[i].position - p).squaredNorm();
                if (d < bestD) bestD = d, best = i;
            }
            sum[best] += p;
            count[best] += 1;
        }
    for (std::size_t i = 0; i < pts.size(); ++i)
        if (count[i] > 0) sum[i] /= count[i];
    return sum;
}

/// Mean distance of the interior points to their cells' centroids.
double meanDistanceToCentroid(const Domain& dom, const std::vector<refine::MeshPoint>& pts) {
    const std::vector<Point2> c = euclideanCellCentroids(dom, pts, 0.02);
    double sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < pts.size(); ++i)
        if (pts[i].kind == refine::PointKind::Interior) sum += (pts[i].position - c[i]).norm(), ++n;
    return sum / n;
}

/// The sub-curves of a point set: on each segment, its points sorted by parameter.
std::vector<refine::SubCurve> subCurvesOf(const Domain& dom, const std::vector<refine::MeshPoint>& pts) {
    std::vector<refine::SubCurve> subs;
    for (std::size_t s = 0; s < dom.segments().size(); ++s) {
        std::vector<std::pair<double, int>> on = {{0.0, dom.segments()[s].a}, {1.0, dom.segments()[s].b}};
        for (std::size_t i = 0; i < pts.size(); ++i)
            if (pts[i].kind == refine::PointKind::Segment && pts[i].segment == int(s))
                on.emplace_back(pts[i].t, int(i));
        std::sort(on.begin(), on.end());
        for (std::size_t k = 0; k + 1 < on.size(); ++k)
            subs.push_back({int(s), on[k].second, on[k + 1].second, on[k].first, on[k + 1].first});
    }
    return subs;
}

/// Quality of the conforming Delaunay triangulation of a point set.
core::QualityReport qualityOf(const Domain& dom, const std::vector<refine::MeshPoint>& pts) {
    return core::measureQuality(refine::conformingTriangulation(dom, pts, subCurvesOf(dom, pts)).mesh, nullptr);
}

}  // namespace

// Euclidean metric: the energy falls, the interior points approach the centroids of their cells
// (measured here by brute force, not by the code under test), the triangulation of the points
// improves, and the boundary constraints hold.
TEST(GeodesicLloyd, EnergyNeverIncreasesAndConstraintsHold) {
    const LloydCase s = refined("key.poly", nullptr, 0.8);
    refine::LloydOptions o;
    o.maxIterations = 6;
    o.relativeTolerance = 0;
    const auto r = refine::geodesicLloyd(s.dom, s.cv, s.points, o);
    const double before = meanDistanceToCentroid(s.dom, s.points), after = meanDistanceToCentroid(s.dom, r.points);
    const core::QualityReport qBefore = qualityOf(s.dom, s.points), qAfter = qualityOf(s.dom, r.points);
    std::printf("Lloyd: mean distance to the cell centroid %.4f -> %.4f; mean q %.3f -> %.3f, min angle %.1f -> %.1f\n",
                before, after, qBefore.q.mean, qAfter.q.mean, qBefore.minAngleDeg.min, qAfter.minAngleDeg.min);
    EXPECT_LT(after, 0.7 * before);
    EXPECT_GT(qAfter.q.mean, qBefore.q.mean);
    ASSERT_GE(r.energy.size(), 2u);
    for (std::size_t k = 1; k < r.energy.size(); ++k) EXPECT_LE(r.energy[k], r.energy[k - 1]) << "iteration " << k;
    EXPECT_LT(r.energy.back(), r.energy.front());
    ASSERT_EQ(r.points.size(), s.points.size());
    for (std::size_t i = 0; i < r.points.size(); ++i) {
        const auto& p = r.points[i];
        EXPECT_EQ(p.kind, s.points[i].kind);
        if (p.kind == refine::PointKind::Corner) {
            EXPECT_EQ(p.position, s.points[i].position);
        }
        if (p.kind == refine::PointKind::Segment) {
            const auto& sg = s.dom.segments()[p.segment];
            EXPECT_LT(segDist(p.position, s.dom.vertices()[sg.a], s.dom.vertices()[sg.b]), 1e-12);
            EXPECT_GT(p.t, 0);
            EXPECT_LT(p.t, 1);
        }
        if (p.kind == refine::PointKind::Interior) {
            EXPECT_TRUE(s.dom.contains(p.position));
        }
    }
    EXPECT_NE(r.stop, refine::LloydStop::Running);
}

TEST(GeodesicLloyd, AnisotropicEnergyNeverIncreases) {
    const MetricField metric = rotatingMetric(square(-1, 11, 120), 1.0, 0.2, 10);
    const LloydCase s = refined("square_hole.poly", &metric, 1.0);
    refine::LloydOptions o;
    o.maxIterations = 5;
    const auto r = refine::geodesicLloyd(s.dom, s.cv, s.points, o);
    for (std::size_t k = 1; k < r.energy.size(); ++k) EXPECT_LE(r.energy[k], r.energy[k - 1]);
    EXPECT_DOUBLE_EQ(r.energy.front(), refine::lloydEnergy(s.cv, s.points));
    EXPECT_DOUBLE_EQ(r.energy.back(), refine::lloydEnergy(s.cv, r.points));
}

// Local re-marching (every trial re-marches only the changed cells and their neighbours) gives
// the energies and points of full marches: the energy of each accepted state equals a full
// march's to 1e-12 relative, the history matches the full-march run to the same tolerance,
// and the local runs re-march fewer nodes.
TEST(GeodesicLloyd, LocalRemarchEqualsFullMarch) {
    const MetricField metric = rotatingMetric(square(-1, 11, 120), 1.0, 0.2, 10);
    const LloydCase s = refined("square_hole.poly", &metric, 1.0);
    refine::LloydOptions o;
    o.maxIterations = 6;
    o.minMove = 0.5;
    o.maxLocalShare = 1;  // always local
    o.localUpdates = false;
    const auto full = refine::geodesicLloyd(s.dom, s.cv, s.points, o);
    o.localUpdates = true;
    refine::GeodesicLloyd l(s.dom, s.cv, s.points, o);
    l.init();
    while (l.step()) {
        const double e = l.energy().back();
        EXPECT_NEAR(e, refine::lloydEnergy(s.cv, l.points()), 1e-12 * e) << "iteration " << l.energy().size() - 1;
    }
    const auto local = l.result();
    ASSERT_EQ(local.energy.size(), full.energy.size());
    for (std::size_t k = 0; k < full.energy.size(); ++k)
        EXPECT_NEAR(local.energy[k], full.energy[k], 1e-12 * full.energy[k]) << "iteration " << k;
    for (std::size_t i = 0; i < full.points.size(); ++i)
        EXPECT_LT((local.points[i].position - full.points[i].position).norm(), 1e-9) << "point " << i;
    for (std::size_t k = 1; k < local.energy.size(); ++k) EXPECT_LE(local.energy[k], local.energy[k - 1]);
    std::printf("re-marched nodes: local %zu, full %zu\n", local.remarchedNodes, full.remarchedNodes);
    EXPECT_LT(local.remarchedNodes, full.remarchedNodes);
}

// The step-wise contract: step() before init() throws std::logic_error, done() is false before
// init(), and run() on a fresh object (it calls init() itself) equals init() + step() until done().
TEST(GeodesicLloyd, StepwiseEqualsOneShot) {
    const LloydCase s = refined("letter_a.poly", nullptr, 0.6);
    refine::LloydOptions o;
    o.maxIterations = 4;
    const auto once = refine::geodesicLloyd(s.dom, s.cv, s.points, o);
    refine::GeodesicLloyd fresh(s.dom, s.cv, s.points, o);
    EXPECT_FALSE(fresh.done());
    EXPECT_THROW(fresh.step(), std::logic_error);
    EXPECT_EQ(fresh.run(), once.stop);
    refine::GeodesicLloyd l(s.dom, s.cv, s.points, o);
    l.init();
    int steps = 0;
    while (!l.done()) steps += l.step();
    EXPECT_EQ(steps, once.iterations);
    EXPECT_EQ(l.stopReason(), once.stop);
    ASSERT_EQ(l.energy(), once.energy);
    ASSERT_EQ(fresh.energy(), once.energy);
    for (std::size_t i = 0; i < once.points.size(); ++i) {
        EXPECT_EQ(l.points()[i].position, once.points[i].position);
        EXPECT_EQ(fresh.points()[i].position, once.points[i].position);
    }
}

TEST(GeodesicLloyd, ConvergesOnUniformSquare) {
    const LloydCase s = refined("square_hole.poly", nullptr, 1.0);
    refine::LloydOptions o;
    o.maxIterations = 200;
    o.relativeTolerance = 1e-3;
    const auto r = refine::geodesicLloyd(s.dom, s.cv, s.points, o);
    EXPECT_TRUE(r.stop == refine::LloydStop::Converged || r.stop == refine::LloydStop::NoDescent)
        << refine::toString(r.stop);
    EXPECT_LT(r.iterations, 200);
}

TEST(GeodesicLloyd, BadInput) {
    const LloydCase s = refined("key.poly", nullptr, 2.0);
    refine::LloydOptions o;
    o.maxIterations = -1;
    EXPECT_THROW(refine::GeodesicLloyd(s.dom, s.cv, s.points, o), core::InputError);
    EXPECT_THROW(refine::GeodesicLloyd(s.dom, s.cv, s.points, {}, std::vector<char>(3, 0)), core::InputError);
    EXPECT_THROW(refine::GeodesicLloyd(s.dom, s.cv, {}, {}), core::InputError);
    o = {};
    o.minMove = -1;
    EXPECT_THROW(refine::GeodesicLloyd(s.dom, s.cv, s.points, o), core::InputError);
    o = {};
    o.maxLocalShare = 1.5;
    EXPECT_THROW(refine::GeodesicLloyd(s.dom, s.cv, s.points, o), core::InputError);
}
