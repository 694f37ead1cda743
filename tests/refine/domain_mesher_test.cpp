// Tests of domain_mesher.hpp (and reference_mesher.hpp): the pipeline's invariants, the
// comparison with CGAL's Delaunay_mesher_2, anisotropic unit meshes after Lloyd, bad input.

#include "riemesh/refine/domain_mesher.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/refine/conforming_triangulation.hpp"
#include "riemesh/refine/reference_mesher.hpp"

#include "domain_fixtures.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using namespace riemesh;
using namespace dtest;

TEST(DomainMesher, InvariantsWithHolesAndSmallAngles) {
    for (const char* name :
         {"key.poly", "letter_a.poly", "small_angles.poly", "sharp_wedge.poly", "square_hole.poly"}) {
        SCOPED_TRACE(name);
        const Domain dom = load(name);
        refine::DomainMeshOptions o;
        o.minAngleDeg = 28;
        o.targetEdge = 0.6;
        o.lloydIterations = 3;
        const auto r = refine::meshDomain(dom, nullptr, o);
        EXPECT_EQ(r.stop, refine::RefinementStop::QualityReached);
        expectConforming(dom, r.mesh);
        const std::vector<SmallAngleZone> zones = smallAngleZones(dom, nullptr);
        std::size_t exempt = 0;
        for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t) {
            if (inSmallAngleZone(zones, r.mesh, t)) {
                ++exempt;
                continue;
            }
            EXPECT_GE(minAngleDeg(r.mesh, t), 28 - 1e-9) << "triangle " << t;
        }
        std::printf("%s: %zu small angles, %zu of %zu triangles exempt\n", name, zones.size(), exempt,
                    r.mesh.triangles.size());
        EXPECT_LE(exempt, exemptionCap(dom, zones, r.mesh.triangles.size()));
        for (std::size_t k = 1; k < r.lloyd.energy.size(); ++k) EXPECT_LE(r.lloyd.energy[k], r.lloyd.energy[k - 1]);
    }
}

TEST(DomainMesher, AgainstCgalDelaunayMesher) {
    for (const char* name : {"key.poly", "letter_a.poly"}) {
        SCOPED_TRACE(name);
        const Domain dom = load(name);
        const double angle = 25, edge = 0.4;
        const auto ref = refine::cgalReferenceMesh(dom, angle, edge);
        const core::TriMesh cg = refine::compactMesh(ref.mesh);
        expectConforming(dom, cg);
        refine::DomainMeshOptions o;
        o.minAngleDeg = angle;
        o.targetEdge = 0;
        const refine::DomainCanvas cv = refine::makeDomainCanvas(dom, nullptr);
        refine::RefinementOptions ro;
        ro.maxRadiusEdge = refine::radiusEdgeForMinAngle(angle);
        ro.maxEdgeLength = edge;
        const auto ours = refine::refineDomain(dom, cv, ro);
        const core::TriMesh mine = refine::compactMesh(ours.mesh);
        expectConforming(dom, mine);
        double minOurs = 180, minCgal = 180;
        for (std::size_t t = 0; t < mine.triangles.size(); ++t) minOurs = std::min(minOurs, minAngleDeg(mine, t));
        for (std::size_t t = 0; t < cg.triangles.size(); ++t) minCgal = std::min(minCgal, minAngleDeg(cg, t));
        EXPECT_GE(minOurs, minCgal);
        const double ratio = double(mine.triangles.size()) / double(cg.triangles.size());
        EXPECT_GT(ratio, 0.8) << mine.triangles.size() << " vs CGAL " << cg.triangles.size();
        EXPECT_LT(ratio, 1.2) << mine.triangles.size() << " vs CGAL " << cg.triangles.size();
    }
}

namespace {

void expectUnitMesh(const Domain& dom, const MetricField& metric, double minShare) {
    refine::DomainMeshOptions o;
    o.targetEdge = 1;
    o.maxRadiusEdge = std::numbers::sqrt2;
    o.lloydIterations = 12;
    const auto r = refine::meshDomain(dom, &metric, o);
    expectConforming(dom, r.mesh);
    core::QualityOptions qo;
    qo.targetLength = 1;
    const auto q = core::measureQuality(r.mesh, &metric, qo);
    EXPECT_GE(q.shareEdgesNearTarget, minShare) << "mean edge " << q.edgeLength.mean;
    const std::vector<SmallAngleZone> zones = smallAngleZones(dom, &metric);
    std::size_t over = 0, counted = 0;
    for (std::size_t t = 0; t < q.triangles.size(); ++t) {
        if (inSmallAngleZone(zones, r.mesh, t)) continue;
        ++counted;
        over += q.triangles[t].radiusEdge > std::numbers::sqrt2 * 1.01;
    }
    std::printf("unit mesh: %.2f %% unit edges, %zu small angles, %zu of %zu triangles exempt\n",
                100 * q.shareEdgesNearTarget, zones.size(), q.triangles.size() - counted, q.triangles.size());
    EXPECT_LE(q.triangles.size() - counted, exemptionCap(dom, zones, q.triangles.size()));
    // The refiner measures in the canvas copy of the metric at the centroid, like the quality
    // module: exact for a constant metric, to interpolation (1%) for a varying one.
    EXPECT_EQ(over, 0u) << over << " of " << counted << " triangles above the bound";
    for (std::size_t k = 1; k < r.lloyd.energy.size(); ++k) EXPECT_LE(r.lloyd.energy[k], r.lloyd.energy[k - 1]);
    EXPECT_GT(r.lloydCoarse.iterations, 0);  // coarse to fine ran
    for (std::size_t k = 1; k < r.lloydCoarse.energy.size(); ++k)
        EXPECT_LE(r.lloydCoarse.energy[k], r.lloydCoarse.energy[k - 1]);
}

}  // namespace

TEST(DomainMesher, AnisotropicConstantRatio10UnitMesh) {
    // Unit square, sizes 0.1 along 30 degrees and 0.01 across (ratio 10).
    core::PolyData pd;
    pd.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    pd.segments = {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 0, 1}};
    const Domain dom(pd);
    const MetricField metric = MetricField::fromSizes(square(-0.1, 1.1, 32), 0.1, 0.01, std::numbers::pi / 6);
    expectUnitMesh(dom, metric, 0.95);
}

TEST(DomainMesher, AnisotropicRotatingUnitMesh) {
    const Domain dom = load("square_hole.poly");
    const MetricField metric = rotatingMetric(square(-1, 11, 240), 1.0, 0.1, 20);
    expectUnitMesh(dom, metric, 0.95);
}

TEST(DomainMesher, AMildlyAnisotropicMetricSeedsLloydIncrementally) {
    // A metric of ratio 1.6 (sizes 0.08 and 0.05, axes turning): no corner of the square is a
    // small angle in it and the axes are too close to isotropic to count as turning, so the
    // incremental refinement seeds Lloyd (no canvas rounds); the rotating-metric test above
    // (ratio 10, 12.7 degrees per edge) is seeded on the canvas.
    core::PolyData pd;
    pd.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    pd.segments = {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 0, 1}};
    const Domain dom(pd);
    const MetricField metric = rotatingMetric(square(-0.1, 1.1, 61), 0.08, 0.05, 8);
    refine::DomainMeshOptions o;
    o.targetEdge = 1;
    o.lloydIterations = 6;
    const auto r = refine::meshDomain(dom, &metric, o);
    EXPECT_EQ(r.refinement.rounds, 0u);  // the seed did not come from the canvas refinement
    EXPECT_GT(r.refinement.triplePoints, 0u);
    EXPECT_GT(r.rerefinement.rounds, 0u);  // the canvas refinement after Lloyd ran
    expectConforming(dom, r.mesh);
    const double ratio = double(r.mesh.triangles.size()) / r.idealTriangles;
    EXPECT_GT(ratio, 0.9) << r.mesh.triangles.size() << " of " << r.idealTriangles;
    EXPECT_LT(ratio, 1.15) << r.mesh.triangles.size() << " of " << r.idealTriangles;
    ASSERT_GT(r.lloydCoarse.iterations + r.lloyd.iterations, 0);
    for (const refine::LloydResult* l : {&r.lloydCoarse, &r.lloyd})
        for (std::size_t k = 1; k < l->energy.size(); ++k) EXPECT_LE(l->energy[k], l->energy[k - 1]);
    EXPECT_EQ(r.lloydCoarse.iterations + r.lloyd.iterations, 6);
    core::QualityOptions qo;
    qo.targetLength = 1;
    const auto q = core::measureQuality(r.mesh, &metric, qo);
    std::printf("mildly anisotropic metric: %zu triangles (T* %.0f), %.2f %% unit edges\n", r.mesh.triangles.size(),
                r.idealTriangles, 100 * q.shareEdgesNearTarget);
    EXPECT_GE(q.shareEdgesNearTarget, 0.9);
}

TEST(DomainMesher, BadInput) {
    const Domain dom = load("key.poly");
    refine::DomainMeshOptions o;
    o.minAngleDeg = 35;
    EXPECT_THROW(refine::meshDomain(dom, nullptr, o), core::InputError);
    o = {};
    o.targetEdge = -1;
    EXPECT_THROW(refine::meshDomain(dom, nullptr, o), core::InputError);
    o = {};
    o.lloydFineIterations = -1;
    EXPECT_THROW(refine::meshDomain(dom, nullptr, o), core::InputError);
    o = {};
    const MetricField small = MetricField::euclidean(square(0, 5, 10));
    EXPECT_THROW(refine::meshDomain(dom, &small, o), core::InputError);
    o.targetEdge = 0.05;
    o.canvas.spacing = 0.1;
    o.maxPoints = 500;
    try {
        refine::meshDomain(dom, nullptr, o);
        FAIL() << "no error at the point budget";
    } catch (const core::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("point budget"), std::string::npos) << e.what();
    }
}

TEST(DomainMesher, SizeEstimateMatchesTheMeshAndRefusesAnImpossibleSize) {
    const Domain dom = load("square_hole.poly");
    const MetricField metric = rotatingMetric(square(-1, 11, 240), 1.0, 0.1, 20);
    for (const MetricField* m : {static_cast<const MetricField*>(nullptr), &metric}) {
        refine::DomainMeshOptions o;
        o.targetEdge = m ? 1.0 : 0.3;
        const refine::MeshSizeEstimate e = refine::estimateMeshSize(dom, m, o);
        EXPECT_NEAR(e.points, 0.5 * e.triangles, 1e-9 * e.triangles);
        const auto r = refine::meshDomain(dom, m, o);
        const double t = double(r.mesh.triangles.size());
        std::printf("%s: estimate %.0f triangles, meshed %.0f\n", m ? "metric" : "Euclidean", e.triangles, t);
        EXPECT_GT(e.triangles, 0.7 * t) << (m ? "metric" : "Euclidean");
        EXPECT_LT(e.triangles, 1.5 * t) << (m ? "metric" : "Euclidean");
        // A budget below the estimate: refused before any work, the message naming both.
        o.maxPoints = std::size_t(0.5 * e.points);
        try {
            refine::meshDomain(dom, m, o);
            FAIL() << "a size above the budget was meshed";
        } catch (const core::InputError& err) {
            const std::string what = err.what();
            EXPECT_NE(what.find("point budget of " + std::to_string(o.maxPoints)), std::string::npos) << what;
            EXPECT_NE(what.find("triangles"), std::string::npos) << what;
        }
    }
    refine::DomainMeshOptions tiny;
    tiny.targetEdge = 1e-9;
    EXPECT_GT(refine::estimateMeshSize(dom, nullptr, tiny).points, 1e18);
    EXPECT_THROW(refine::meshDomain(dom, nullptr, tiny), core::InputError);
}

TEST(DomainMesher, ProgressReportsEveryRoundWithItsCounts) {
    const Domain dom = load("key.poly");
    refine::DomainMeshOptions o;
    o.minAngleDeg = 28;
    o.targetEdge = 0.3;
    o.lloydIterations = 2;
    std::vector<refine::DomainMeshProgress> seen;
    o.progress = [&](const refine::DomainMeshProgress& p) { seen.push_back(p); };
    const auto r = refine::meshDomain(dom, nullptr, o);
    ASSERT_FALSE(seen.empty());
    int refinementRounds = 0, lloydIterations = 0;
    for (std::size_t k = 0; k < seen.size(); ++k) {
        if (k > 0) {
            EXPECT_GE(seen[k].seconds, seen[k - 1].seconds);
        }
        EXPECT_GT(seen[k].points, 0u);
        if (seen[k].stage == "lloyd") {
            ++lloydIterations;
            continue;
        }
        EXPECT_GT(seen[k].triangles, 0u) << seen[k].stage;
        if (seen[k].stage == "refinement") ++refinementRounds;
    }
    EXPECT_EQ(refinementRounds, r.refinement.rounds);
    EXPECT_EQ(lloydIterations, 2);
}
