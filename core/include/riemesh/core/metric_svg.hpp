#pragma once
/// \file metric_svg.hpp
/// SVG pictures of metrics on meshes: the mesh (svg.hpp) with each vertex's unit ball drawn as
/// an ellipse, scaled by `ellipseScale` (0.5: the ellipses of a unit mesh's neighbours touch).

#include "riemesh/core/mesh_metric.hpp"
#include "riemesh/core/svg.hpp"

#include <ostream>
#include <string>

namespace riemesh::core {

struct MetricSvgOptions {
    SvgOptions mesh;                        ///< the drawing of the mesh under the ellipses
    double ellipseScale = 0.5;              ///< ellipse = the unit ball {v : v^T M v <= 1} times this (> 0)
    std::string ellipseStroke = "#c2410c";  ///< CSS colour of the ellipses
    double ellipseStrokeWidthPx = 0.75;     ///< their width, pixels
    std::size_t maxEllipses = 4000;         ///< at most this many (every k-th vertex beyond it)
};

/// Draws the metric's mesh and an ellipse at its vertices. Throws InputError for bad options.
void writeMetricSvg(std::ostream& out, const MeshMetric& metric, const MetricSvgOptions& options = {});
/// Same, written atomically to `path`.
void writeMetricSvg(const std::string& path, const MeshMetric& metric, const MetricSvgOptions& options = {});

}  // namespace riemesh::core
