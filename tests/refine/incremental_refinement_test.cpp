// Tests of incremental_refinement.hpp (and the domain mesher's incremental path): conformity,
// the size bound on every triangle, the angle bound away from small input angles, Shewchuk's
// small-angle rule decided here from the geometry alone, constant anisotropic metrics.

#include "riemesh/refine/incremental_refinement.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/refine/conforming_triangulation.hpp"
#include "riemesh/refine/domain_mesher.hpp"
#include "riemesh/refine/reference_mesher.hpp"

#include "domain_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

using namespace riemesh;
using namespace dtest;

namespace {

/// A wedge with an `deg` degree angle at the origin, sides of length 1.
Domain wedge(double deg) {
    core::PolyData d;
    const double a = deg * std::numbers::pi / 180;
    d.vertices = {{0, 0}, {1, 0}, {std::cos(a), std::sin(a)}};
    d.segments = {{0, 1, 0}, {1, 2, 0}, {2, 0, 0}};
    return Domain(std::move(d));
}

/// The unit square with a thin triangular hole touching its bottom side at (0.5, 0): two angles
/// of about 14 degrees in the domain at that point.
Domain holeTouchingTheBoundary() {
    core::PolyData d;
    d.vertices = {{0, 0}, {0.5, 0}, {1, 0}, {1, 1}, {0, 1}, {0.9, 0.1}, {0.9, 0.2}};
    d.segments = {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 4, 1}, {4, 0, 1}, {1, 5, 2}, {5, 6, 2}, {6, 1, 2}};
    d.holes = {{0.8, 0.14}};
    return Domain(std::move(d));
}

/// The small input angles of a domain: apex vertex, the two segments, the angle in degrees.
struct SmallAngle {
    int vertex;
    int from, to;
    double deg;
};

std::vector<SmallAngle> smallAngles(const Domain& dom) {
    std::vector<SmallAngle> out;
    for (const auto& a : dom.angles())
        if (a.angleDeg < 60) out.push_back({a.vertex, a.from, a.to, a.angleDeg});
    return out;
}

/// Segment that p lies on strictly between its ends, or -1.
int segmentThrough(const Domain& dom, const Point2& p) {
    const double scale =
        std::max(dom.bounds().max.x() - dom.bounds().min.x(), dom.bounds().max.y() - dom.bounds().min.y());
    for (std::size_t s = 0; s < dom.segments().size(); ++s) {
        const Point2& a = dom.vertices()[std::size_t(dom.segments()[s].a)];
        const Point2& b = dom.vertices()[std::size_t(dom.segments()[s].b)];
        if (p != a && p != b && segDist(p, a, b) < 1e-12 * scale) return int(s);
    }
    return -1;
}

bool touchesApex(const Domain& dom, const std::vector<SmallAngle>& small, const TriMesh& m, std::size_t t) {
    for (int v : m.triangles[t])
        for (const SmallAngle& a : small)
            if (m.vertices[std::size_t(v)] == dom.vertices()[std::size_t(a.vertex)]) return true;
    return false;
}

double circumradius(const TriMesh& m, std::size_t t) {
    const auto& T = m.triangles[t];
    const Point2 &a = m.vertices[std::size_t(T[0])], &b = m.vertices[std::size_t(T[1])],
                 &c = m.vertices[std::size_t(T[2])];
    return (b - a).norm() * (c - b).norm() * (a - c).norm() / (2 * m.doubleArea(t));
}

struct Checked {
    double minAwayFromApices = 180;  ///< smallest angle of the triangles that touch no apex
    std::size_t exempt = 0;          ///< triangles with a corner at a small-angle apex
};

/// Meshes `dom` at 28 degrees and size `size` and asserts, on every triangle: the size bound,
/// the angle bound unless it has a corner at a small-angle apex, and that the flags are exactly
/// the triangles with such a corner.
Checked meshAndCheck(const Domain& dom, double size) {
    refine::DomainMeshOptions o;
    o.minAngleDeg = 28;
    o.targetEdge = size;
    const refine::DomainMeshResult r = refine::meshDomain(dom, nullptr, o);
    EXPECT_EQ(r.stop, refine::RefinementStop::QualityReached);
    expectConforming(dom, r.mesh);
    const std::vector<SmallAngle> small = smallAngles(dom);
    Checked c;
    EXPECT_EQ(r.nearSmallAngle.size(), r.mesh.triangles.size());
    for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t) {
        EXPECT_LE(circumradius(r.mesh, t), r.maxCircumradius * (1 + 1e-9)) << "triangle " << t;
        const bool apex = touchesApex(dom, small, r.mesh, t);
        const double angle = minAngleDeg(r.mesh, t);
        EXPECT_EQ(bool(r.nearSmallAngle[t]), apex) << "triangle " << t;
        if (apex) {
            ++c.exempt;
            continue;
        }
        c.minAwayFromApices = std::min(c.minAwayFromApices, angle);
        EXPECT_GE(angle, 28 - 1e-9) << "triangle " << t;
    }
    return c;
}

}  // namespace

TEST(IncrementalRefinement, SmallInputAnglesKeepTheShellBoundAndTheSizeEverywhere) {
    struct Case {
        const char* name;
        Domain dom;
        double size;
    };
    std::vector<Case> cases;
    cases.push_back({"spiky_horse.poly", load("spiky_horse.poly"), 0.3});
    cases.push_back({"small_angles.poly", load("small_angles.poly"), 0.5});
    cases.push_back({"sharp_wedge.poly", load("sharp_wedge.poly"), 0.5});
    cases.push_back({"6 degree wedge", wedge(6), 0.05});
    cases.push_back({"1 degree wedge", wedge(1), 0.05});
    cases.push_back({"0.5 degree needle", wedge(0.5), 0.05});
    cases.push_back({"hole touching the boundary", holeTouchingTheBoundary(), 0.05});
    for (const Case& k : cases) {
        SCOPED_TRACE(k.name);
        const Checked c = meshAndCheck(k.dom, k.size);
        std::printf("%s: smallest angle away from the apices %.2f deg, %zu triangles at an apex\n", k.name,
                    c.minAwayFromApices, c.exempt);
    }
}

TEST(IncrementalRefinement, TheHorseAwayFromTheApicesAgainstCgal) {
    // At size = diagonal / 30: the smallest angle of the triangles that touch no apex, ours and
    // CGAL's Delaunay_mesher_2 (28 degrees, its edge bound = our longest edge).
    const Domain dom = load("spiky_horse.poly");
    const auto box = dom.bounds();
    const Checked c = meshAndCheck(dom, (box.max - box.min).norm() / 30);
    refine::DomainMeshOptions o;
    o.minAngleDeg = 28;
    o.targetEdge = (box.max - box.min).norm() / 30;
    const auto ours = refine::meshDomain(dom, nullptr, o);
    const auto ref = refine::cgalReferenceMesh(dom, 28, core::measureQuality(ours.mesh, nullptr).edgeLength.max);
    const TriMesh cg = refine::compactMesh(ref.mesh);
    const std::vector<SmallAngle> small = smallAngles(dom);
    double cgal = 180;
    for (std::size_t t = 0; t < cg.triangles.size(); ++t)
        if (!touchesApex(dom, small, cg, t)) cgal = std::min(cgal, minAngleDeg(cg, t));
    std::printf("horse: away from the apices %.2f deg (%zu triangles), CGAL %.2f deg (%zu triangles)\n",
                c.minAwayFromApices, ours.mesh.triangles.size(), cgal, cg.triangles.size());
    EXPECT_GE(c.minAwayFromApices, std::max(cgal, 19.1) - 1e-9);
}

TEST(IncrementalRefinement, RegionsMarkersAndAreasAsTheDomainSays) {
    const Domain dom = load("regions.poly");
    refine::IncrementalRefinementOptions o;
    o.maxRadiusEdge = refine::radiusEdgeForMinAngle(30);
    o.faceMaxArea.assign(dom.faces().size(), 0.0);
    for (std::size_t f = 0; f < dom.faces().size(); ++f) o.faceMaxArea[f] = dom.faceMaxArea(int(f));
    const auto r = refine::refineIncrementally(dom, o);
    EXPECT_EQ(r.stop, refine::RefinementStop::QualityReached);
    ASSERT_TRUE(core::checkMesh(r.mesh).ok());
    double area = 0;
    for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t) area += 0.5 * r.mesh.doubleArea(t);
    EXPECT_NEAR(area, dom.area(), 1e-9 * dom.area());
    // Every segment (interfaces and open polylines too) is the union of its constrained edges.
    std::vector<double> covered(dom.segments().size(), 0.0);
    for (const auto& e : r.mesh.edges) {
        const Point2& p = r.mesh.vertices[std::size_t(e.a)];
        const Point2& q = r.mesh.vertices[std::size_t(e.b)];
        const int s = segmentThrough(dom, 0.5 * (p + q));
        ASSERT_GE(s, 0);
        covered[std::size_t(s)] += (p - q).norm();
    }
    for (std::size_t s = 0; s < dom.segments().size(); ++s)
        EXPECT_NEAR(covered[s], (dom.vertices()[dom.segments()[s].a] - dom.vertices()[dom.segments()[s].b]).norm(),
                    1e-9);
    ASSERT_EQ(r.mesh.triangleAttributes.size(), r.mesh.triangles.size());
    for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t) {
        const int f = r.triangleFaces[t];
        EXPECT_EQ(r.mesh.triangleAttributes[t], dom.faceAttribute(f));
        if (dom.faceMaxArea(f) > 0) {
            EXPECT_LE(0.5 * r.mesh.doubleArea(t), dom.faceMaxArea(f) * (1 + 1e-9));
        }
    }
    for (const auto& e : r.mesh.edges) {
        const int s =
            segmentThrough(dom, 0.5 * (r.mesh.vertices[std::size_t(e.a)] + r.mesh.vertices[std::size_t(e.b)]));
        const int marker = dom.segments()[std::size_t(s)].marker;
        EXPECT_EQ(e.marker, marker != 0 ? marker : 1);
    }
}

TEST(IncrementalRefinement, AConstantMetricIsTheEuclideanRefinementOfTheMappedDomain) {
    const Domain dom = load("key.poly");
    const Tensor2 M = Tensor2::fromSizes(0.05, 0.2, 0.4);
    const MetricField metric = MetricField::constant(square(-1, 11, 8), M);
    refine::DomainMeshOptions o;
    o.minAngleDeg = 30;
    o.targetEdge = 1;
    const auto r = refine::meshDomain(dom, &metric, o);
    EXPECT_EQ(r.stop, refine::RefinementStop::QualityReached);
    EXPECT_EQ(r.canvas.size(), 0u);  // no canvas for a constant metric
    expectConforming(dom, r.mesh);
    const core::QualityReport q = core::measureQuality(r.mesh, &metric);
    for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t) {
        if (r.nearSmallAngle[t]) continue;
        EXPECT_LE(q.triangles[t].radiusEdge, r.maxRadiusEdge * (1 + 1e-9)) << "triangle " << t;
    }
}

TEST(IncrementalRefinement, OffCentresNeverBreakTheBoundsAndCutThePointCount) {
    const Domain dom = load("spiky_horse.poly");
    refine::IncrementalRefinementOptions o;
    o.maxRadiusEdge = refine::radiusEdgeForMinAngle(33);
    const auto with = refine::refineIncrementally(dom, o);
    o.offCentres = false;
    const auto without = refine::refineIncrementally(dom, o);
    for (const auto* r : {&with, &without}) {
        EXPECT_EQ(r->stop, refine::RefinementStop::QualityReached);
        expectConforming(dom, r->mesh);
        for (std::size_t t = 0; t < r->mesh.triangles.size(); ++t)
            if (!r->nearSmallAngle[t]) {
                EXPECT_GE(minAngleDeg(r->mesh, t), 33 - 1e-9);
            }
    }
    EXPECT_GT(with.stats.offCentres, 0u);
    std::printf("horse at 33 degrees: %zu points with off-centres, %zu without\n", with.points.size(),
                without.points.size());
    EXPECT_LT(with.points.size(), without.points.size());
}

TEST(IncrementalRefinement, BadOptionsAndTheBudget) {
    const Domain dom = load("letter_a.poly");
    refine::IncrementalRefinementOptions o;
    o.maxRadiusEdge = 0.5;
    EXPECT_THROW(refine::refineIncrementally(dom, o), core::InputError);
    o = {};
    o.maxCircumradius = 0;
    EXPECT_THROW(refine::refineIncrementally(dom, o), core::InputError);
    o = {};
    o.metric = Tensor2{1, 2, 1};
    EXPECT_THROW(refine::refineIncrementally(dom, o), core::InputError);
    o = {};
    o.maxCircumradius = 1e-3;
    o.maxPoints = 500;
    EXPECT_EQ(refine::refineIncrementally(dom, o).stop, refine::RefinementStop::PointBudget);
}

TEST(IncrementalRefinement, ProgressComesEveryFewPointsWithGrowingCounts) {
    const Domain dom = load("letter_a.poly");
    refine::IncrementalRefinementOptions o;
    o.maxRadiusEdge = refine::radiusEdgeForMinAngle(28);
    o.maxCircumradius = 0.02;
    o.progressEvery = 500;
    std::vector<std::size_t> points, triangles;
    o.progress = [&](std::size_t p, std::size_t t) {
        points.push_back(p);
        triangles.push_back(t);
    };
    const auto r = refine::refineIncrementally(dom, o);
    ASSERT_GE(points.size(), 2u) << r.points.size() << " points";
    EXPECT_LE(points.size(), r.points.size() / 500);
    for (std::size_t k = 1; k < points.size(); ++k) {
        EXPECT_GE(points[k], points[k - 1] + 500);
        EXPECT_GT(triangles[k], triangles[k - 1]);
    }
    EXPECT_LE(points.back(), r.points.size());
}

TEST(IncrementalRefinement, AVaryingMetricRefinesWithoutACanvasAsTheCanvasRefinerDoes) {
    // A metric of anisotropy 10 whose directions turn by 180 degrees over 20 units, on a domain
    // with a hole: the incremental path (no Lloyd) against the round-based canvas refiner.
    const Domain dom = load("square_hole.poly");
    const MetricField metric = rotatingMetric(square(-1, 11, 240), 1.0, 0.1, 20);
    refine::DomainMeshOptions o;
    o.targetEdge = 1;
    const auto r = refine::meshDomain(dom, &metric, o);
    EXPECT_EQ(r.stop, refine::RefinementStop::QualityReached);
    EXPECT_EQ(r.canvas.size(), 0u);
    EXPECT_EQ(r.refinement.rounds, 0);
    expectConforming(dom, r.mesh);
    core::QualityOptions qo;
    qo.targetLength = 1;
    const core::QualityReport q = core::measureQuality(r.mesh, &metric, qo);
    const std::vector<SmallAngleZone> zones = smallAngleZones(dom, &metric);
    std::size_t above = 0, counted = 0;
    for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t) {
        if (inSmallAngleZone(zones, r.mesh, t)) continue;
        ++counted;
        above += q.triangles[t].radiusEdge > r.maxRadiusEdge * 1.1;
    }
    // The canvas refiner of the same bounds (the path meshDomain took before for this metric).
    const refine::DomainCanvas cv = refine::makeDomainCanvas(dom, &metric, {});
    refine::RefinementOptions ro;
    ro.maxRadiusEdge = r.maxRadiusEdge;
    ro.maxCircumradius = r.maxCircumradius;
    const auto old = refine::refineDomain(dom, cv, ro);
    const core::TriMesh oldMesh = refine::compactMesh(old.mesh);
    const core::QualityReport qOld = core::measureQuality(oldMesh, &metric, qo);
    std::printf(
        "varying metric: %zu triangles (canvas refiner %zu), unit edges %.2f %% (%.2f %%), "
        "%zu of %zu above 1.1 rho*, q mean %.3f (%.3f)\n",
        r.mesh.triangles.size(), oldMesh.triangles.size(), 100 * q.shareEdgesNearTarget,
        100 * qOld.shareEdgesNearTarget, above, counted, q.q.mean, qOld.q.mean);
    // The flips after the refinement may leave a few triangles above the bound in the centroid
    // metric (the refinement measures in the corner mean); the bulk meets it.
    EXPECT_LE(double(above), 0.02 * double(counted));
    EXPECT_GE(q.shareEdgesNearTarget, qOld.shareEdgesNearTarget - 0.02);
    const double ratio = double(r.mesh.triangles.size()) / double(oldMesh.triangles.size());
    EXPECT_GT(ratio, 0.9);
    EXPECT_LT(ratio, 1.1);
}

namespace {

/// A metric symmetric about the diagonal x = y of the unit square (a front along the circle of
/// radius 0.5 about the origin, sizes `across` there and 0.05 along it), each tensor scaled by
/// 1 + a deterministic relative perturbation of at most 2e-13.
MetricField diagonalFront(int n, double across) {
    const GridGeometry g = square(-0.05, 1.05, n);
    riemesh::core::Grid2<Tensor2> t(g);
    unsigned state = 12345;
    for (int r = 0; r < g.height; ++r)
        for (int c = 0; c < g.width; ++c) {
            const Point2 p = g.position(r, c);
            const double rad = std::max(p.norm(), 1e-3), front = std::abs(rad - 0.5);
            const double angle = std::atan2(p.y(), p.x());
            state = state * 1664525u + 1013904223u;
            const double noise = 1 + 2e-13 * (double(state >> 8) / double(1u << 24) - 0.5);
            const Tensor2 m = Tensor2::fromSizes(across + 0.3 * front, 0.05, angle);
            t(r, c) = Tensor2(m.m11 * noise, m.m12 * noise, m.m22 * noise);
        }
    return MetricField(std::move(t));
}

}  // namespace

TEST(IncrementalRefinement, WalksStayShortOnAMetricSymmetricAboutALine) {
    // Point location walks from the bad triangle itself: a few faces per Steiner point. A middle of a
    // longest edge located in a face instead of splitting its edge made a triangle flat below the
    // predicates' tolerance, which no metric flip removes; refined again and again along the edge's
    // line, such triangles once cost minutes of walks across their growing stack.
    const Domain dom = load("unit_square.poly");
    for (double across : {0.001, 0.0005}) {
        const MetricField metric = diagonalFront(221, across);
        refine::IncrementalRefinementOptions o;
        o.field = &metric;
        o.metric = metric.tensors()(0, 0);
        o.maxRadiusEdge = refine::radiusEdgeForMinAngle(28);
        o.maxCircumradius = 1 / std::sqrt(3.0);
        const auto r = refine::refineIncrementally(dom, o);
        EXPECT_EQ(r.stop, refine::RefinementStop::QualityReached);
        EXPECT_GT(r.stats.edgeSplits, 50u);
        EXPECT_GE(r.stats.walks, r.stats.steinerPoints);
        EXPECT_LE(r.stats.walkSteps, 2 * r.points.size())
            << across << ": " << r.stats.walks << " walks for " << r.points.size() << " points";
        expectConforming(dom, r.mesh);
        // No triangle is flat: its height is far above the predicates' 1e-12 of its longest side.
        for (const auto& t : r.mesh.triangles) {
            const Point2 a = r.mesh.vertices[t[0]], b = r.mesh.vertices[t[1]], c = r.mesh.vertices[t[2]];
            const double l = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
            EXPECT_GT(((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x()) / l, 1e-6);
        }
    }
}
