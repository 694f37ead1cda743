#pragma once
/// \file path_relax.hpp
/// Private: length-minimising relaxation of a backtracked geodesic polyline.

#include "riemesh/core/metric_field.hpp"

#include <vector>

namespace riemesh::fastmarch {

/// Moves the interior points of `path` (end points fixed) toward a minimiser of the discrete
/// energy sum_j |p_{j+1} - p_j|^2_{M(midpoint_j)}, whose minimisers are constant-speed discrete
/// geodesics. Each iteration solves the block-tridiagonal system with the midpoint metrics
/// frozen and the metric-derivative term taken from the previous iterate. Returns the
/// relaxed polyline; the caller decides whether to keep it.
std::vector<core::Point2> relaxPath(const core::MetricField& metric, const std::vector<core::Point2>& path,
                                    int iterations);

/// Metric length of a polyline, metric at segment midpoints.
double polylineLength(const core::MetricField& metric, const std::vector<core::Point2>& path);

}  // namespace riemesh::fastmarch
