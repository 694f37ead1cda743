#pragma once
/// \file dual_check.hpp
/// Private: one check of the straight-line dual of a Voronoi diagram (see triangulation.hpp):
/// the triangles that pass, the defects found, and candidate points that repair them.

#include "riemesh/core/grid.hpp"
#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/point.hpp"
#include "riemesh/fastmarch/voronoi.hpp"
#include "riemesh/refine/triangulation.hpp"

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace riemesh::refine::detail {

/// A node to insert and its distance to the sample when the defect was found.
struct Candidate {
    std::uint32_t node = 0;
    double value = 0;  ///< metric length units
};

struct DualInput {
    const core::MetricField* metric = nullptr;
    const fastmarch::VoronoiDiagram* diagram = nullptr;
    const std::vector<core::Point2>* sites = nullptr;  ///< by label
    const core::Grid2<double>* distance = nullptr;
    const core::Grid2<std::int32_t>* labels = nullptr;
    bool coverRectangle = false;
};

struct DualCheck {
    std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise label triples that passed
    DualDefects defects;
    std::vector<Candidate> candidates;
    std::vector<std::pair<int, int>> boundaryEdges;  ///< directed, interior on the left
    int boundaryLoops = 0;
};

/// Runs every check. Candidates may repeat; the caller deduplicates.
DualCheck checkDual(const DualInput& in);

}  // namespace riemesh::refine::detail
