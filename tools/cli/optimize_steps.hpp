#pragma once
/// \file optimize_steps.hpp
/// The mesh optimisation steps shared by `riemesh optimize`, `riemesh domain` and `riemesh image`:
/// --remesh L, --flips, --odt N | --cpt N, --angles MIN,MAX (refine/: remeshing.hpp, edge_flips.hpp,
/// smoothing.hpp, angle_bounds.hpp), run in that order in a metric. Every step keeps the mesh
/// valid: no inverted triangle, constrained (boundary and feature) edges never flipped, corners
/// never moved, boundary vertices only sliding along their curve (refine/mesh_topology.hpp).

#include "command.hpp"

#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/core/trimesh.hpp"
#include "riemesh/refine/mesh_topology.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace riemesh::cli {

/// The requested steps, as parsed from the command line.
struct OptimizeSteps {
    double remesh = 0;                ///< --remesh: target edge length in metric units (0 = no remeshing)
    int remeshRounds = 10;            ///< --remesh-rounds: rounds of remeshing
    bool flips = false;               ///< --flips: valence flips, then metric Delaunay flips
    int odt = 0;                      ///< --odt: ODT smoothing sweeps (0 = none)
    int cpt = 0;                      ///< --cpt: CPT smoothing sweeps (0 = none; excludes --odt)
    std::string angles;               ///< --angles: "MIN,MAX" in degrees (empty = no angle repair)
    refine::TopologyOptions topology; ///< --corner-angle: corner detection on the boundary

    /// True when at least one step is requested.
    bool any() const;
    /// Throws UsageError "<command>: --angles must be MIN,MAX ..." for a malformed --angles.
    void checkUsage(const std::string& command) const;
};

/// Adds --remesh, --remesh-rounds, --flips, --odt, --cpt, --angles and --corner-angle to `cmd`
/// (one option group, the same names and descriptions in every command).
void addOptimizeOptions(CLI::App& cmd, OptimizeSteps& steps);

/// Runs the requested steps on `mesh` in order (metric nullptr = Euclidean), printing one line
/// per step; returns one JSON object per step ({"step": name, ...figures}).
nlohmann::json runOptimizeSteps(const OptimizeSteps& steps, refine::HalfEdgeMesh& mesh,
                                const core::MetricField* metric, const Context& ctx);

/// Where and how optimizeMesh measures and keeps the mesh.
struct OptimizeSetting {
    const core::MetricField* metric = nullptr;  ///< the metric of the steps and of the quality (nullptr = Euclidean)
    core::QualityOptions quality;               ///< target edge length of the quality figures
    bool printLengths = false;                  ///< print the share of edges near the target length
    std::vector<int> fixedVertices;             ///< boundary vertices that never move (e.g. a domain's input vertices)
};

/// What optimizeMesh did.
struct OptimizeOutcome {
    nlohmann::json steps;                   ///< runOptimizeSteps' figures
    core::QualityReport before, after;      ///< quality in the setting's metric
    core::MeshCheck checkBefore, checkAfter;

    /// {"steps": ..., "before": quality, "after": quality} (quality_json.hpp).
    nlohmann::json json() const;
};

/// Runs the steps on `mesh` in place: prints the quality ("  before: ..."), each step and the
/// quality after ("  after: ..."). Throws std::runtime_error when the result is not a valid mesh.
OptimizeOutcome optimizeMesh(const OptimizeSteps& steps, core::TriMesh& mesh, const OptimizeSetting& setting,
                             const Context& ctx);

}  // namespace riemesh::cli
