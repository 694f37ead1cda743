#pragma once
/// \file domain_canvas.hpp
/// The fast-marching canvas of a planar domain: a regular grid covering the domain's bounding
/// box, the metric resampled on it, and node masks (docs/design.md 2.4).
///
/// - `inside`: nodes inside the domain (Domain::rasterize); these carry the Lloyd energy.
/// - `mask`: `inside` plus every node within one spacing of a boundary segment, so that a
///   source on the boundary always has its nearest node in the mask (FastMarcher requires it)
///   and fronts reach the boundary from both sides of it.
///
/// Resolution (automatic unless CanvasOptions::spacing > 0): the spacing is the smallest of
/// (a) the Euclidean length of the target edge where the metric is largest, divided by
/// nodesPerEdge (when a target edge is given), (b) the shortest input segment / 2, and
/// (c) the largest bounding-box side / minNodesPerSide; it is then enlarged until the grid has
/// at most maxNodes nodes. The canvas only steers where points go and carries Lloyd's energy;
/// the final triangulation is exact (conforming_triangulation.hpp), so a coarse canvas costs
/// quality of the point placement, never validity.

#include "riemesh/core/domain.hpp"
#include "riemesh/core/grid.hpp"
#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/tensor.hpp"

#include <cstddef>
#include <cstdint>

namespace riemesh::refine {

struct CanvasOptions {
    double spacing = 0;                ///< physical node spacing; <= 0 = automatic
    double targetEdge = 0;             ///< target edge length in metric units (0 = none), for the automatic spacing
    double nodesPerEdge = 3;           ///< canvas nodes per target edge (automatic spacing)
    int minNodesPerSide = 64;          ///< at least this many nodes across the larger bounding-box side
    std::size_t maxNodes = 6'000'000;  ///< cap on the grid size (nodes)
};

struct DomainCanvas {
    core::MetricField metric;          ///< the metric on the canvas nodes
    core::Grid2<std::uint8_t> inside;  ///< 1 = node inside the domain
    core::Grid2<std::uint8_t> mask;    ///< 1 = node usable by fast marching (inside + boundary band)
    bool constantMetric = true;        ///< every node carries the same tensor
    core::Tensor2 meanTensor;          ///< mean tensor over the inside nodes
    double maxEigenvalue = 1;          ///< largest tensor eigenvalue over the nodes (1 / length^2)
    const core::GridGeometry& geometry() const { return metric.geometry(); }
};

/// Throws InputError naming both rectangles unless `metric` covers the domain's bounding box.
void requireMetricCovers(const core::Domain& domain, const core::MetricField& metric);

/// Builds the canvas. `metric` (nullptr = Euclidean) must cover the domain's bounding box
/// (InputError naming both rectangles otherwise); it is sampled bilinearly on the canvas.
/// Throws InputError for a non-positive explicit spacing that gives more than maxNodes nodes.
DomainCanvas makeDomainCanvas(const core::Domain& domain, const core::MetricField* metric,
                              const CanvasOptions& options = {});

/// U interpolated at a physical point from the four surrounding nodes, using only finite
/// values (the smallest finite corner value plus the cone |p - node|_M when some are +inf);
/// +inf when no corner is finite.
double interpolateDistance(const core::Grid2<double>& distance, const core::MetricField& metric, const core::Point2& p);

}  // namespace riemesh::refine
