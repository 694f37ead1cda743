#include "riemesh/refine/smoothing.hpp"

#include "riemesh/core/domain.hpp"
#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/refine/conforming_triangulation.hpp"
#include "riemesh/refine/domain_mesher.hpp"
#include "test_meshes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

using namespace riemesh;
using namespace riemesh::refine;
using core::Point2;
using core::Tensor2;

namespace {

/// The usual ODT/CPT smoothing demonstration (reference figures: X.-M. Fu, lecture *Remeshing*): a square
/// mesh with jittered interior vertices.
core::TriMesh seedMesh() {
    core::TriMesh m = testmesh::latticeSquare(14);
    testmesh::jitterInterior(m, 0.32 / 14, 10);  // min q 0.144, mean q 0.872
    return m;
}

void expectNonIncreasing(const std::vector<double>& e) {
    ASSERT_GE(e.size(), 2u);
    for (std::size_t i = 1; i < e.size(); ++i) EXPECT_LE(e[i], e[i - 1] * (1 + 1e-12)) << "iteration " << i;
    EXPECT_LT(e.back(), e.front());
}

}  // namespace

TEST(SmoothingEnergy, TriangleFormulasMatchQuadrature) {
    // The integrands are quadratic, so the edge-midpoint rule (weights |T|/3) is exact:
    // check the closed forms against it, in an anisotropic tensor.
    const Tensor2 m = Tensor2::fromEigen(2.0, 30.0, 0.4);
    const Point2 a(0.1, 0.2), b(1.3, 0.1), c(0.4, 0.9);
    const double area = 0.5 * core::orient2d(a, b, c) * std::sqrt(m.det());
    const Point2 corners[3] = {a, b, c};
    // ODT: int (u_hat - u) for u = x^T M x (u_hat linear, equal to u at the corners).
    double odt = 0, cpt = 0;
    for (int k = 0; k < 3; ++k) {
        const Point2 &p = corners[k], &q = corners[(k + 1) % 3];
        const Point2 x = 0.5 * (p + q);
        odt += area / 3 * (0.5 * (m.quad(p) + m.quad(q)) - m.quad(x));
        cpt += area / 3 * (m.quad(x - a) + m.quad(x - b) + m.quad(x - c));
    }
    EXPECT_NEAR(odtTriangleEnergy(a, b, c, m), odt, 1e-12 * odt);
    EXPECT_NEAR(cptTriangleEnergy(a, b, c, m), cpt, 1e-12 * cpt);
    EXPECT_EQ(odtTriangleEnergy(a, c, b, m), 0.0);  // inverted
}

TEST(SmoothingEnergy, MetricCircumcentreIsEquidistantInTheMetric) {
    const Tensor2 m = Tensor2::fromEigen(1.0, 25.0, -0.7);
    const Point2 a(0, 0), b(1, 0.2), c(0.3, 0.8);
    const Point2 o = metricCircumcentre(a, b, c, m);
    EXPECT_NEAR(m.norm(o - a), m.norm(o - b), 1e-12);
    EXPECT_NEAR(m.norm(o - a), m.norm(o - c), 1e-12);
    const Point2 e = metricCircumcentre(a, b, c, Tensor2::identity());
    EXPECT_NEAR((e - a).norm(), (e - c).norm(), 1e-12);
}

TEST(Smoothing, OdtReproducesTheSeedExperiment) {
    core::TriMesh mesh = seedMesh();
    const core::QualityReport before = core::measureQuality(mesh, nullptr);
    // The reference start: min q 0.141, mean q 0.875.
    EXPECT_NEAR(before.q.min, 0.141, 0.01);
    EXPECT_NEAR(before.q.mean, 0.875, 0.01);
    const core::TriMesh start = mesh;
    SmoothingOptions o;
    o.maxIterations = 100;
    const SmoothingResult r = smoothMesh(mesh, nullptr, o);
    const core::QualityReport after = core::measureQuality(mesh, nullptr);
    EXPECT_GE(after.q.min, 0.70);   // reference: 0.709
    EXPECT_GE(after.q.mean, 0.96);  // reference: 0.964
    expectNonIncreasing(r.energies);
    EXPECT_EQ(r.energies.size(), std::size_t(r.iterations) + 1);
    testmesh::expectConforming(start, mesh, {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    std::printf("ODT: min q %.3f -> %.3f, mean q %.3f -> %.3f, %d sweeps (%s), energy %.6g -> %.6g\n", before.q.min,
                after.q.min, before.q.mean, after.q.mean, r.iterations, toString(r.stop), r.energies.front(),
                r.energies.back());
}

TEST(Smoothing, CptReachesSimilarFigures) {
    core::TriMesh mesh = seedMesh();
    const core::QualityReport before = core::measureQuality(mesh, nullptr);
    const core::TriMesh start = mesh;
    SmoothingOptions o;
    o.method = SmoothingMethod::Cpt;
    o.maxIterations = 100;
    const SmoothingResult r = smoothMesh(mesh, nullptr, o);
    const core::QualityReport after = core::measureQuality(mesh, nullptr);
    EXPECT_GE(after.q.min, 0.70);   // reference: 0.708
    EXPECT_GE(after.q.mean, 0.96);  // reference: 0.967
    expectNonIncreasing(r.energies);
    EXPECT_NEAR(r.energies.front(), 5 * smoothingEnergy(start, nullptr, SmoothingMethod::Odt),
                1e-9 * r.energies.front());
    testmesh::expectConforming(start, mesh, {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    std::printf("CPT: min q %.3f -> %.3f, mean q %.3f -> %.3f, %d sweeps (%s)\n", before.q.min, after.q.min,
                before.q.mean, after.q.mean, r.iterations, toString(r.stop));
}

// The step-wise contract: step() before init() throws std::logic_error, done() is false before
// init(), and run() on a fresh object (it calls init() itself) equals init() + step() until done().
TEST(Smoothing, StepWiseAndOneShotAgree) {
    const core::TriMesh start = seedMesh();
    SmoothingOptions o;
    o.maxIterations = 6;  // the active set empties at the seventh sweep (Converged)
    o.relativeTolerance = 0;
    HalfEdgeMesh a(start), b(start);
    Smoother oneShot(a, nullptr, o);
    const SmoothingResult ra = oneShot.run();
    Smoother stepWise(b, nullptr, o);
    EXPECT_FALSE(stepWise.done());
    EXPECT_THROW(stepWise.step(), std::logic_error);
    EXPECT_EQ(b.toTriMesh().vertices, start.vertices) << "a refused step() must not move anything";
    stepWise.init();
    int steps = 0;
    while (!stepWise.done()) {
        ASSERT_TRUE(stepWise.step());
        ++steps;
        EXPECT_TRUE(core::checkMesh(b.toTriMesh()).ok());
    }
    EXPECT_FALSE(stepWise.step());
    EXPECT_EQ(steps, 6);
    EXPECT_EQ(ra.iterations, stepWise.result().iterations);
    EXPECT_EQ(ra.energies, stepWise.result().energies);
    const core::TriMesh ma = a.toTriMesh(), mb = b.toTriMesh();
    EXPECT_EQ(ma.vertices, mb.vertices);
    EXPECT_EQ(ma.triangles, mb.triangles);
    EXPECT_EQ(ra.stop, OptimizeStop::MaxIterations);
}

TEST(Smoothing, AnisotropicOdtImprovesQualityInTheMetric) {
    // A constant metric: smoothing in it is isotropic smoothing of the mapped mesh, so quality
    // in the metric must improve and the metric energy must not increase.
    core::TriMesh mesh = testmesh::latticeSquare(12);
    testmesh::jitterInterior(mesh, 0.3 / 12, 3);
    const core::MetricField metric = testmesh::constantMetric(Tensor2::fromEigen(1, 4, 0.5));
    const double q0 = core::measureQuality(mesh, &metric).q.mean;
    SmoothingOptions o;
    o.maxIterations = 30;
    const SmoothingResult r = smoothMesh(mesh, &metric, o);
    expectNonIncreasing(r.energies);
    EXPECT_GT(core::measureQuality(mesh, &metric).q.mean, q0 + 0.02);
    EXPECT_TRUE(core::checkMesh(mesh).ok());
}

TEST(Smoothing, QualityFloorKeepsTrianglesFromFlatteningAgainstLongEdges) {
    // The 10-degree wedge: next to the tip the canvas refinement (protecting balls, see
    // delaunay_refinement.hpp) leaves long boundary edges, and unguarded ODT moves flatten
    // triangles against them (the local energy still drops).
    const core::Domain dom = core::readPoly(std::string(RIEMESH_SOURCE_DIR) + "/samples/sharp_wedge.poly");
    refine::RefinementOptions ro;
    ro.maxRadiusEdge = refine::radiusEdgeForMinAngle(20);
    ro.maxCircumradius = 1.4 * 0.1 / std::sqrt(3.0);
    const core::TriMesh mesh =
        refine::compactMesh(refine::refineDomain(dom, refine::makeDomainCanvas(dom, nullptr), ro).mesh);
    const double q0 = core::measureQuality(mesh, nullptr).q.min;
    SmoothingOptions o;
    o.maxIterations = 5;
    core::TriMesh guarded = mesh, unguarded = mesh;
    expectNonIncreasing(smoothMesh(guarded, nullptr, o).energies);
    o.minQuality = 0;
    smoothMesh(unguarded, nullptr, o);
    EXPECT_LT(core::measureQuality(unguarded, nullptr).q.min, 0.1);
    EXPECT_GE(core::measureQuality(guarded, nullptr).q.min, q0);
    EXPECT_TRUE(core::checkMesh(guarded).ok());
}

TEST(Smoothing, RejectsAnInvalidMesh) {
    core::TriMesh mesh = testmesh::latticeSquare(4);
    std::swap(mesh.triangles[0][1], mesh.triangles[0][2]);  // inverted
    EXPECT_THROW(smoothMesh(mesh, nullptr), core::InputError);
}

// Local work: after the first sweep only the vertices near a significant move are visited, and
// the energies are summed move by move: they must equal the energy measured on the mesh, and
// the result must be as good as visiting every vertex in every sweep (energy within 0.2 %) for
// fewer visits.
TEST(Smoothing, LocalSweepsTrackTheEnergyAndMatchFullSweeps) {
    const core::MetricField metric = testmesh::constantMetric(Tensor2::fromEigen(1, 4, 0.5));
    for (const core::MetricField* m : {static_cast<const core::MetricField*>(nullptr), &metric}) {
        for (SmoothingMethod method : {SmoothingMethod::Odt, SmoothingMethod::Cpt}) {
            core::TriMesh local = seedMesh(), full = seedMesh();
            SmoothingOptions o;
            o.method = method;
            o.maxIterations = 30;
            o.relativeTolerance = 0;
            HalfEdgeMesh he(local);
            const SmoothingResult r = Smoother(he, m, o).run();
            expectNonIncreasing(r.energies);
            EXPECT_NEAR(r.energies.back(), smoothingEnergy(he, m, method), 1e-9 * r.energies.front());
            local = he.toTriMesh();
            o.activeMove = 0;
            const SmoothingResult rf = smoothMesh(full, m, o);
            const double ql = core::measureQuality(local, m).q.mean, qf = core::measureQuality(full, m).q.mean;
            EXPECT_GT(ql, qf - 0.005) << toString(method);
            EXPECT_NEAR(r.energies.back(), rf.energies.back(), 2e-3 * rf.energies.back()) << toString(method);
            EXPECT_LT(r.moves + r.rejected, rf.moves + rf.rejected);
        }
    }
}

// The active set: after the first sweep, a vertex whose closed star did not move significantly
// in the sweep before is not visited (it keeps its position exactly, although a full sweep moves
// it). (LocalSweepsTrackTheEnergyAndMatchFullSweeps compares the final energies.)
TEST(Smoothing, ActiveSetSkipsVerticesWhoseStarDidNotMove) {
    // A smoothed lattice with one interior vertex pushed off its place.
    core::TriMesh start = testmesh::latticeSquare(14);
    SmoothingOptions o;
    o.flips = false;
    o.relativeTolerance = 0;
    o.activeMove = 0;
    o.maxIterations = 200;
    smoothMesh(start, nullptr, o);
    int centre = 0;
    for (std::size_t v = 0; v < start.vertices.size(); ++v)
        if ((start.vertices[v] - Point2(0.5, 0.5)).norm() <
            (start.vertices[std::size_t(centre)] - Point2(0.5, 0.5)).norm())
            centre = int(v);
    start.vertices[std::size_t(centre)] += Point2(0.3 / 14, 0.1 / 14);

    o.activeMove = 0.02;
    o.maxIterations = 2;
    HalfEdgeMesh local(start), full(start);
    Smoother s(local, nullptr, o);
    s.init();
    std::vector<Point2> p0, p1;
    for (int v = 0; v < local.vertexSlots(); ++v) p0.push_back(local.position(v));
    ASSERT_TRUE(s.step());
    for (int v = 0; v < local.vertexSlots(); ++v) p1.push_back(local.position(v));
    // Still stars: every vertex of the closed star moved by less than half the threshold.
    std::vector<int> still;
    for (int v = 0; v < local.vertexSlots(); ++v) {
        double shortest = 1e300, moved = (p1[std::size_t(v)] - p0[std::size_t(v)]).norm();
        local.forEachOutgoing(v, [&](int h) {
            const int w = local.target(h);
            shortest = std::min(shortest, (p1[std::size_t(w)] - p1[std::size_t(v)]).norm());
            moved = std::max(moved, (p1[std::size_t(w)] - p0[std::size_t(w)]).norm());
        });
        if (local.kind(v) == VertexKind::Interior && moved < 0.5 * o.activeMove * shortest) still.push_back(v);
    }
    ASSERT_GT(still.size(), start.vertices.size() / 2);
    ASSERT_TRUE(s.step());
    // The same second sweep over every vertex, from the mesh after the first sweep.
    for (int v = 0; v < full.vertexSlots(); ++v) full.setPosition(v, p1[std::size_t(v)]);
    SmoothingOptions all = o;
    all.activeMove = 0;
    all.maxIterations = 1;
    Smoother(full, nullptr, all).run();
    int fullMoved = 0;
    for (int v : still) {
        EXPECT_EQ(local.position(v), p1[std::size_t(v)]) << "vertex " << v << " was visited";
        fullMoved += full.position(v) != p1[std::size_t(v)];
    }
    EXPECT_GT(fullMoved, 0);  // the full sweep does move some of them: skipping them is observable
}

// startRings: a local start with a ring limit never moves a vertex more than that many edges
// from the start set, although without the limit the active set spreads beyond it.
TEST(Smoothing, StartRingsBoundTheLocalSweeps) {
    const core::TriMesh jittered = seedMesh();
    SmoothingOptions o;
    o.flips = false;
    o.relativeTolerance = 0;
    o.maxIterations = 6;
    int centre = 0;
    for (std::size_t v = 0; v < jittered.vertices.size(); ++v)
        if ((jittered.vertices[v] - Point2(0.5, 0.5)).norm() <
            (jittered.vertices[std::size_t(centre)] - Point2(0.5, 0.5)).norm())
            centre = int(v);
    HalfEdgeMesh probe(jittered);
    std::vector<int> ring(std::size_t(probe.vertexSlots()), -1), front{centre};
    ring[std::size_t(centre)] = 0;
    for (int d = 1; !front.empty(); ++d) {
        std::vector<int> next;
        for (int v : front)
            for (int x : probe.neighbourVertices(v))
                if (ring[std::size_t(x)] < 0) ring[std::size_t(x)] = d, next.push_back(x);
        front = next;
    }
    for (const int rings : {1, -1}) {
        o.startRings = rings;
        HalfEdgeMesh he(jittered);
        Smoother s(he, nullptr, o);
        s.init({centre});
        s.run();
        int movedBeyond = 0, movedWithin = 0;
        for (int v = 0; v < he.vertexSlots(); ++v) {
            const bool moved = he.position(v) != probe.position(v);
            (ring[std::size_t(v)] > 1 ? movedBeyond : movedWithin) += moved;
        }
        EXPECT_GT(movedWithin, 1) << rings;
        if (rings == 1)
            EXPECT_EQ(movedBeyond, 0);
        else
            EXPECT_GT(movedBeyond, 0);
    }
}
