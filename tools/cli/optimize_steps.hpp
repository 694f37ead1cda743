#pragma once
/// \file optimize_steps.hpp
/// The command-line face of the mesh optimisation steps shared by `riemesh optimize`,
/// `riemesh domain` and `riemesh image`: --remesh L, --remesh-rounds N, --flips, --odt N | --cpt N,
/// --angles MIN,MAX, --corner-angle D parsed into refine::MeshOptimizationOptions
/// (refine/mesh_optimization.hpp, which runs them), and the printing and JSON of the result.

#include "command.hpp"

#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/trimesh.hpp"
#include "riemesh/refine/mesh_optimization.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>

namespace riemesh::cli {

/// The step options as given on the command line.
struct OptimizeSteps {
    refine::MeshOptimizationOptions options;  ///< --remesh, --remesh-rounds, --flips, --corner-angle go straight in
    int odt = 0;                              ///< --odt: ODT smoothing sweeps (0 = none)
    int cpt = 0;                              ///< --cpt: CPT smoothing sweeps (0 = none; excludes --odt)
    std::string angles;                       ///< --angles: "MIN,MAX" in degrees (empty = no angle repair)

    /// True when at least one step is requested.
    bool any() const;
    /// The library options; throws UsageError "<command>: --angles must be MIN,MAX ..." for a
    /// malformed --angles.
    refine::MeshOptimizationOptions resolve(const std::string& command) const;
};

/// Adds --remesh, --remesh-rounds, --flips, --odt, --cpt, --angles and --corner-angle to `cmd`
/// (one option group, the same names and descriptions in every command).
void addOptimizeOptions(CLI::App& cmd, OptimizeSteps& steps);

/// Prints (print(ctx, ...)) "  <when> N vertices, M triangles; q ...; angles ..[; edges near target P %]".
void printQuality(const char* when, const core::QualityReport& q, bool withLengths, const Context& ctx);

/// Prints the quality before, one line per step and the quality after (with -v, each step's
/// time on stderr); returns {"steps": [one object per step], "before": ..., "after": ...}.
/// `options` are those the result was run with.
nlohmann::json reportOptimization(const refine::MeshOptimizationResult& result,
                                  const refine::MeshOptimizationOptions& options, bool printLengths,
                                  const Context& ctx);

/// refine::optimizeMesh on `mesh` in place, then reportOptimization.
nlohmann::json optimizeAndReport(core::TriMesh& mesh, const core::MetricField* metric,
                                 const refine::MeshOptimizationOptions& options, bool printLengths, const Context& ctx);

}  // namespace riemesh::cli
