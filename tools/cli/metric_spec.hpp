#pragma once
/// \file metric_spec.hpp
/// The `--metric` argument shared by commands: a NumPy file or a preset.
///
/// Forms (W x H nodes; "W" alone means W x W; angles in degrees from the x axis):
///   FILE.npy                          H x W x 3 array (m11, m12, m22), or H x W scalar field
///                                     read as a speed W (default; M = W^-2 Id) or a cost w (--scalar cost; M = w^2 Id)
///   FILE.sol | FILE.msh | FILE.node   a metric on a mesh (core/metric_io.hpp; a .sol's mesh is FILE.mesh),
///                                     interpolated log-Euclidean and sampled on a canvas over the mesh's
///                                     bounding box (core::MeshMetric::canvasFor, --metric-spacing)
///   euclidean:WxH                     identity tensor
///   constant:WxH:m11,m12,m22          the same tensor everywhere
///   sizes:WxH:size1,size2,angleDeg    unit-mesh edge length size1 along angleDeg, size2 across
///   rotating:WxH:ratio                anisotropy `ratio`, cheap direction turning by 180 degrees
///                                     from the left edge to the right edge of the grid
///   circular:WxH:ratio                anisotropy `ratio`, cheap direction tangent to circles
///                                     around the grid centre
/// Physical placement of the nodes: `origin` and `spacing` (node [row i, col j] at
/// origin + spacing * (j, i)).

#include "riemesh/core/metric_field.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace riemesh::cli {

/// Options every metric-taking command shares.
struct MetricArgs {
    std::string spec;              ///< FILE.npy or a preset (see above)
    std::string origin = "0,0";    ///< physical position of node (0, 0), "x,y"
    double spacing = 1.0;          ///< physical distance between nodes
    std::string scalar = "speed";  ///< how an H x W .npy is read: "speed" (default) or "cost" (core::parseScalarKind)
    double meshSpacing = 0;        ///< canvas spacing for a metric on a mesh (physical units; 0 = automatic)
};

/// Adds --metric, --origin, --spacing, --scalar and --metric-spacing to `cmd`.
void addMetricOptions(CLI::App& cmd, MetricArgs& args, bool required = true);

/// Builds and validates the metric. Throws core::InputError (bad file or values) or
/// UsageError (malformed spec).
core::MetricField loadMetric(const MetricArgs& args);

/// Parses "x,y" into a point; `what` names the option in the error message.
core::Point2 parsePoint(const std::string& text, const std::string& what);

}  // namespace riemesh::cli
