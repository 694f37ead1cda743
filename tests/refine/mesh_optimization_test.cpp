/// \file mesh_optimization_test.cpp
/// The optimisation entry point (mesh_optimization.hpp): steps in order, the vertex map through
/// collapses and compaction, the name pairs of the refine enums.
#include "riemesh/refine/mesh_optimization.hpp"

#include "riemesh/core/error.hpp"
#include "test_meshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <set>
#include <string>

using namespace riemesh;
using namespace riemesh::refine;
using core::Point2;

namespace {

/// Vertices of the top side (y = 1) strictly between the corners: high indices, so any collapse
/// below them shifts their index in the compacted output.
std::vector<int> topSideVertices(const core::TriMesh& m) {
    std::vector<int> out;
    for (std::size_t v = 0; v < m.vertices.size(); ++v)
        if (m.vertices[v].y() == 1.0 && m.vertices[v].x() > 0 && m.vertices[v].x() < 1) out.push_back(int(v));
    return out;
}

/// Checks the map: injective, into the output, each fixed vertex kept at its exact position.
void expectVertexMap(const std::vector<int>& map, const core::TriMesh& before, const core::TriMesh& after,
                     const std::vector<int>& fixed) {
    ASSERT_EQ(map.size(), before.vertices.size());
    std::set<int> targets;
    for (int w : map) {
        if (w < 0) continue;
        ASSERT_LT(std::size_t(w), after.vertices.size());
        EXPECT_TRUE(targets.insert(w).second) << "two input vertices map to output vertex " << w;
    }
    std::size_t shifted = 0;
    for (int v : fixed) {
        const int w = map[std::size_t(v)];
        ASSERT_GE(w, 0) << "fixed vertex " << v << " was removed";
        EXPECT_EQ(after.vertices[std::size_t(w)], before.vertices[std::size_t(v)]) << "fixed vertex " << v;
        shifted += w != v;
    }
    EXPECT_GT(shifted, 0u) << "no fixed vertex was renumbered: the test does not exercise the map";
}

}  // namespace

TEST(MeshOptimization, VertexMapFollowsFixedVerticesThroughCollapses) {
    core::TriMesh mesh = testmesh::latticeSquare(20);  // h = 0.05
    const core::TriMesh start = mesh;
    MeshOptimizationOptions o;
    o.remeshLength = 0.15;  // coarsening: many collapses, also along the boundary
    o.topology.fixedVertices = topSideVertices(mesh);
    ASSERT_GE(o.topology.fixedVertices.size(), 10u);
    const MeshOptimizationResult r = optimizeMesh(mesh, nullptr, o);
    ASSERT_TRUE(r.remesh.has_value());
    std::size_t collapses = 0;
    for (const RemeshRound& round : r.remesh->rounds) collapses += round.collapses;
    EXPECT_GT(collapses, 100u);
    EXPECT_LT(mesh.vertices.size(), start.vertices.size() / 2);
    std::size_t removed = 0;
    for (int w : r.vertexMap) removed += w < 0;
    EXPECT_GE(removed, start.vertices.size() - mesh.vertices.size());  // every output vertex has at most one source
    expectVertexMap(r.vertexMap, start, mesh, o.topology.fixedVertices);
    EXPECT_TRUE(r.checkAfter.ok());
    EXPECT_EQ(r.after.triangleCount, mesh.triangles.size());
    EXPECT_EQ(r.before.triangleCount, start.triangles.size());
}

TEST(MeshOptimization, RemeshTriMeshOverloadReturnsTheVertexMap) {
    core::TriMesh mesh = testmesh::latticeSquare(20);
    const core::TriMesh start = mesh;
    RemeshOptions o;
    o.targetLength = 0.15;
    o.topology.fixedVertices = topSideVertices(mesh);
    const RemeshResult r = remesh(mesh, nullptr, o);
    expectVertexMap(r.vertexMap, start, mesh, o.topology.fixedVertices);
}

TEST(MeshOptimization, StepsRunInOrder) {
    core::TriMesh mesh = testmesh::latticeSquare(12);
    testmesh::jitterInterior(mesh, 0.02, 7);
    MeshOptimizationOptions o;
    o.remeshLength = 0.1;
    o.flips = true;
    o.smoothingSweeps = 3;
    o.angles = AngleRange{30, 110};
    std::vector<OptimizationStep> called;
    o.progress = [&](OptimizationStep s) { called.push_back(s); };
    const MeshOptimizationResult r = optimizeMesh(mesh, nullptr, o);
    const std::vector<OptimizationStep> want{OptimizationStep::Remesh, OptimizationStep::Flips,
                                             OptimizationStep::Smoothing, OptimizationStep::Angles};
    EXPECT_EQ(called, want);
    ASSERT_EQ(r.steps.size(), want.size());
    for (std::size_t k = 0; k < want.size(); ++k) EXPECT_EQ(r.steps[k].step, want[k]);
    EXPECT_TRUE(r.remesh && r.valenceFlips && r.delaunayFlips && r.smoothing && r.angles);
    EXPECT_EQ(r.smoothing->iterations, 3);
    EXPECT_GE(r.after.shareEdgesNearTarget, 0.9);  // quality measured at the remeshing length

    // Two steps only: the others leave no figures; no vertex is removed or moved, the map is a
    // permutation (the steps renumber the mesh in space) that carries every vertex to its position.
    core::TriMesh again = testmesh::latticeSquare(12);
    const core::TriMesh input = again;
    MeshOptimizationOptions two;
    two.flips = true;
    two.angles = AngleRange{20, 130};
    const MeshOptimizationResult s = optimizeMesh(again, nullptr, two);
    ASSERT_EQ(s.steps.size(), 2u);
    EXPECT_EQ(s.steps[0].step, OptimizationStep::Flips);
    EXPECT_EQ(s.steps[1].step, OptimizationStep::Angles);
    EXPECT_FALSE(s.remesh || s.smoothing);
    ASSERT_EQ(s.vertexMap.size(), input.vertices.size());
    ASSERT_EQ(again.vertices.size(), input.vertices.size());
    std::vector<int> hits(input.vertices.size(), 0);
    for (std::size_t v = 0; v < s.vertexMap.size(); ++v) {
        ASSERT_GE(s.vertexMap[v], 0);
        ++hits[std::size_t(s.vertexMap[v])];
        EXPECT_EQ(again.vertices[std::size_t(s.vertexMap[v])], input.vertices[v]);
    }
    EXPECT_EQ(std::count(hits.begin(), hits.end(), 1), std::ptrdiff_t(hits.size()));
}

TEST(MeshOptimization, BadOptionsLeaveTheMeshUnchanged) {
    core::TriMesh mesh = testmesh::latticeSquare(6);
    const core::TriMesh start = mesh;
    MeshOptimizationOptions o;
    o.flips = true;
    o.angles = AngleRange{70, 120};
    EXPECT_THROW(optimizeMesh(mesh, nullptr, o), core::InputError);
    o.angles.reset();
    o.smoothingSweeps = -1;
    EXPECT_THROW(optimizeMesh(mesh, nullptr, o), core::InputError);
    EXPECT_EQ(mesh.vertices, start.vertices);
    EXPECT_EQ(mesh.triangles, start.triangles);
}

TEST(MeshOptimization, ComposedVertexMaps) {
    EXPECT_EQ(composeVertexMaps({2, -1, 0, 1}, {5, -1, 3}), (std::vector<int>{3, -1, 5, -1}));
}

TEST(MeshOptimization, NamePairsRoundTripAndRejectUnknownNames) {
    for (SmoothingMethod m : {SmoothingMethod::Odt, SmoothingMethod::Cpt})
        EXPECT_EQ(parseSmoothingMethod(toString(m)), m);
    for (FlipCriterion c : {FlipCriterion::MetricDelaunay, FlipCriterion::Valence})
        EXPECT_EQ(parseFlipCriterion(toString(c)), c);
    EXPECT_STREQ(toString(SmoothingMethod::Cpt), "cpt");
    EXPECT_STREQ(toString(FlipCriterion::MetricDelaunay), "delaunay");
    EXPECT_STREQ(toString(OptimizationStep::Angles), "angles");
    try {
        parseSmoothingMethod("lloyd");
        FAIL() << "no error for an unknown name";
    } catch (const core::InputError& e) {
        EXPECT_EQ(std::string(e.what()), "smoothing method 'lloyd' is unknown: expected odt or cpt");
    }
    EXPECT_THROW(parseFlipCriterion("Delaunay"), core::InputError);  // names are case-sensitive
}

TEST(MeshOptimization, CompactionDropsUnreferencedVerticesInTheMap) {
    // An unreferenced vertex first: smoothing removes no vertex, but the output drops it and
    // every other index shifts down by one.
    core::TriMesh mesh = testmesh::latticeSquare(6);
    mesh.vertices.insert(mesh.vertices.begin(), Point2(5, 5));
    for (auto& t : mesh.triangles)
        for (int& v : t) ++v;
    const std::size_t n = mesh.vertices.size();
    SmoothingOptions o;
    o.maxIterations = 2;
    const SmoothingResult r = smoothMesh(mesh, nullptr, o);
    ASSERT_EQ(r.vertexMap.size(), n);
    EXPECT_EQ(r.vertexMap[0], -1);
    for (std::size_t v = 1; v < n; ++v) EXPECT_EQ(r.vertexMap[v], int(v) - 1);
    EXPECT_EQ(mesh.vertices.size(), n - 1);
}
