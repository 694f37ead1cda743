#pragma once
/// \file remeshing.hpp
/// Edge-based remeshing to a target edge length L in the metric (docs/design.md 2.7; Botsch &
/// Kobbelt's incremental remeshing done in the metric):
/// each round splits edges longer than splitRatio x L (4/3) at their midpoint, collapses
/// edges shorter than collapseRatio x L (4/5) unless the collapse would create an edge longer
/// than splitRatio x L or invert a triangle, flips edges to equalise valences and to the metric
/// Delaunay property, and relaxes vertices by metric ODT smoothing.
///
/// Boundary conformity: a split of a boundary or feature edge puts the new vertex on the
/// curve (arc-length midpoint); a curve vertex is only collapsed along its curve into its
/// neighbour; corners are never removed or moved (see mesh_topology.hpp).
/// Edge lengths are integrated along the edge (core::integratedLength with edgeSamples pieces),
/// once per position of the edge's ends (cached in the mesh, HalfEdgeMesh::edgeLength).

#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/trimesh.hpp"
#include "riemesh/refine/mesh_topology.hpp"
#include "riemesh/refine/optimize_stop.hpp"
#include "riemesh/refine/smoothing.hpp"

#include <cstddef>
#include <vector>

namespace riemesh::refine {

struct RemeshOptions {
    double targetLength = 1.0;         ///< target edge length L, metric length units
    double splitRatio = 4.0 / 3.0;     ///< split edges longer than splitRatio x L
    double collapseRatio = 4.0 / 5.0;  ///< collapse edges shorter than collapseRatio x L
    int maxIterations = 10;            ///< rounds of split / collapse / flip / smooth
    bool valenceFlips = true;          ///< equalise valences each round
    int smoothingIterations = 3;       ///< metric ODT sweeps each round (0 = none)
    /// After the first round, flip and relax only around the vertices the round's splits and
    /// collapses changed (local work); false = over the whole mesh every round.
    bool localRounds = true;
    /// After the last round, collapse the edges still shorter than L / sqrt 2 unless that makes
    /// an edge longer than L sqrt 2, split those still longer than L sqrt 2, flip and relax around
    /// them, then move an end of each edge still outside [L / sqrt 2, L sqrt 2] (the band
    /// RemeshRound::shareNearTarget counts) towards length L.
    bool bandPass = true;
    /// A move of that pass may not take its star's worst metric quality below min(this, the worst
    /// before the move); unitless, in [0, 1].
    double relocateQuality = 0.6;
    int edgeSamples = 2;       ///< pieces per edge for integrated metric lengths (>= 1)
    TopologyOptions topology;  ///< corner detection
};

/// What one round did.
struct RemeshRound {
    std::size_t splits = 0, collapses = 0, flips = 0;
    std::size_t triangles = 0;   ///< after the round
    double shareNearTarget = 0;  ///< share of edges with length in [L / sqrt 2, L sqrt 2] after the round
    double energy = 0;           ///< ODT energy after the round (see smoothing.hpp)
};

struct RemeshResult {
    OptimizeStop stop = OptimizeStop::MaxIterations;  ///< Converged: a round split and collapsed nothing
    int iterations = 0;
    std::vector<RemeshRound> rounds;
    /// TriMesh overload: per input vertex, its index in the output (-1 when collapsed). Empty from
    /// the HalfEdgeMesh form, whose vertex slots are stable (mesh_topology.hpp).
    std::vector<int> vertexMap;
};

/// Splits every edge longer than `limit` (metric units), longest first, at its metric midpoint
/// (half the integrated length from each end; a boundary edge at the middle of its curve piece);
/// returns the count. `changed` (optional) receives the new vertices and the quads' vertices.
std::size_t splitLongEdges(HalfEdgeMesh& mesh, const core::MetricField* metric, double limit, int edgeSamples = 2,
                           std::vector<int>* changed = nullptr);
/// Collapses edges shorter than `low`, shortest first, unless that creates an edge longer
/// than `high` or inverts a triangle; returns the count. `changed` (optional) receives each
/// kept vertex and its neighbours after the collapse.
std::size_t collapseShortEdges(HalfEdgeMesh& mesh, const core::MetricField* metric, double low, double high,
                               int edgeSamples = 2, std::vector<int>* changed = nullptr);
/// Metric lengths of every edge of the mesh (each undirected edge once).
std::vector<double> metricEdgeLengths(const HalfEdgeMesh& mesh, const core::MetricField* metric, int edgeSamples = 2);

/// Step-wise remeshing (one round per step) of a HalfEdgeMesh that must outlive it.
///
/// Step-wise contract (the same for every step-wise class): init() starts or restarts; step()
/// before init() throws std::logic_error; done() is false before init(); run() calls init()
/// when it has not been called, then step() until done().
class Remesher {
public:
    Remesher(HalfEdgeMesh& mesh, const core::MetricField* metric, const RemeshOptions& options = {});
    /// Checks the options (core::InputError for a non-positive target or bad ratios).
    void init();
    /// One round (splits, collapses, flips, relaxation); false (nothing done) when done().
    bool step();
    bool done() const { return done_; }
    /// init() if needed, then step() until done().
    const RemeshResult& run();
    const RemeshResult& result() const { return result_; }

private:
    HalfEdgeMesh& mesh_;
    const core::MetricField* metric_;
    RemeshOptions options_;
    RemeshResult result_;
    bool initialised_ = false;
    bool done_ = false;
};

/// One-shot remeshing of a mesh in place. Throws core::InputError when the mesh is invalid.
RemeshResult remesh(core::TriMesh& mesh, const core::MetricField* metric, const RemeshOptions& options = {});

}  // namespace riemesh::refine
