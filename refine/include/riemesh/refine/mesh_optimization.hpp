#pragma once
/// \file mesh_optimization.hpp
/// The mesh optimisation steps as one entry point, the one behind `riemesh optimize`, the steps
/// of `riemesh domain` and `riemesh image`, and the Python `optimize_mesh`:
///
/// 1. remeshing to a target edge length in the metric (remeshing.hpp),
/// 2. flips: valence flips, then flips to the metric Delaunay property (edge_flips.hpp),
/// 3. ODT or CPT smoothing (smoothing.hpp),
/// 4. angle repair to [min, max] degrees in the metric (angle_bounds.hpp),
///
/// each optional, always in that order, on one HalfEdgeMesh. Every step keeps the mesh valid:
/// no inverted triangle, constrained (boundary and feature) edges never flipped, corners (and
/// the listed fixed vertices) never moved, other boundary vertices only sliding along their
/// curve (mesh_topology.hpp). Remeshing and angle repair remove vertices by collapses and the
/// output is compacted, so the result carries the map from input to output vertex indices:
/// fixed vertices and per-vertex flags follow by index.

#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/trimesh.hpp"
#include "riemesh/refine/angle_bounds.hpp"
#include "riemesh/refine/edge_flips.hpp"
#include "riemesh/refine/mesh_topology.hpp"
#include "riemesh/refine/remeshing.hpp"
#include "riemesh/refine/smoothing.hpp"

#include <functional>
#include <optional>
#include <vector>

namespace riemesh::refine {

/// An angle interval in the metric, degrees.
struct AngleRange {
    double minDeg = 25;   ///< smallest acceptable angle, degrees, in [0, 60)
    double maxDeg = 120;  ///< largest acceptable angle, degrees, in (60, 180]
};

/// The steps of optimizeMesh, in the order they run.
enum class OptimizationStep {
    Remesh,     ///< split / collapse / flip / smooth to remeshLength
    Flips,      ///< valence flips, then metric Delaunay flips
    Smoothing,  ///< ODT or CPT sweeps
    Angles,     ///< angle repair
};

/// "remesh", "flips", "smoothing" or "angles".
const char* toString(OptimizationStep step);

/// Which steps run and how; the defaults run none (as the command line without step options).
struct MeshOptimizationOptions {
    double remeshLength = 0;  ///< remeshing target edge length L, metric length units (0 = no remeshing)
    int remeshRounds = 10;    ///< rounds of remeshing (>= 1)
    /// With remeshing: target lengths (metric units, > 0, coarsest first) remeshed to first, for
    /// coarseRemeshRounds rounds each, on the same mesh (boundary vertices keep sliding on the
    /// input's curves). A multilevel start: from a mesh far from the target (say a uniform mesh
    /// for a strongly graded metric) the work of reaching remeshLength is then a few rounds on
    /// ever larger but well-shaped meshes instead of splits and collapses of the whole input.
    std::vector<double> coarseRemeshLengths;
    int coarseRemeshRounds = 2;                        ///< rounds at each coarse length (>= 1)
    bool flips = false;                                ///< valence flips, then metric Delaunay flips
    SmoothingMethod smoothing = SmoothingMethod::Odt;  ///< energy of the smoothing step
    int smoothingSweeps = 0;                           ///< smoothing sweeps (0 = no smoothing)
    std::optional<AngleRange> angles;                  ///< angle repair bounds (none = no repair)
    /// Corner detection (cornerAngleDeg, degrees) and fixedVertices: indices into the input mesh
    /// of constrained vertices that never move (e.g. a domain's input vertices).
    TopologyOptions topology;
    /// Target edge length of the quality figures, metric length units (0 = remeshLength when
    /// remeshing, else 1).
    double qualityTargetLength = 0;
    /// Called as each step starts (may be empty).
    std::function<void(OptimizationStep)> progress;

    /// True when at least one step is requested.
    bool any() const { return remeshLength > 0 || flips || smoothingSweeps > 0 || angles.has_value(); }
};

/// One step that ran.
struct OptimizationStepRecord {
    OptimizationStep step = OptimizationStep::Remesh;
    double seconds = 0;     ///< wall-clock time of the step
    double cpuSeconds = 0;  ///< processor time of the step (std::clock: the whole process), seconds
};

struct MeshOptimizationResult {
    std::vector<OptimizationStepRecord> steps;  ///< the steps run, in order
    std::vector<RemeshResult> coarseRemesh;     ///< one per MeshOptimizationOptions::coarseRemeshLengths
    std::optional<RemeshResult> remesh;         ///< figures of each step that ran
    std::optional<FlipResult> valenceFlips, delaunayFlips;
    std::optional<SmoothingResult> smoothing;
    std::optional<AngleBoundsResult> angles;
    core::QualityReport before, after;  ///< quality in the metric (core::measureQuality)
    core::MeshCheck checkBefore, checkAfter;
    /// Per input vertex: its index in the output mesh, -1 when a collapse removed it (or it was
    /// unreferenced).
    std::vector<int> vertexMap;
};

/// Runs the requested steps on `mesh` in place (metric nullptr = Euclidean). Throws
/// core::InputError for bad options or an invalid input mesh (the mesh is then unchanged),
/// std::runtime_error when the result is not a valid mesh (a defect of a step).
MeshOptimizationResult optimizeMesh(core::TriMesh& mesh, const core::MetricField* metric,
                                    const MeshOptimizationOptions& options);

/// Composes two vertex maps: first then second (entries -1 stay -1).
std::vector<int> composeVertexMaps(const std::vector<int>& first, const std::vector<int>& second);

}  // namespace riemesh::refine
