#pragma once
/// \file grid_cells.hpp
/// Private helpers: the grid cell holding a physical point, and its nearest node.

#include "riemesh/core/grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace riemesh::fastmarch {

/// Distinct corner nodes of the grid cell that holds a point (1, 2 or 4 on degenerate grids).
struct CellCorners {
    int count = 0;
    std::size_t node[4] = {0, 0, 0, 0};
    int row0 = 0, col0 = 0;  ///< lower-left corner
    double fx = 0, fy = 0;   ///< position in the cell, in [0, 1]
};

/// Cell of `p` (clamped into the node rectangle); the last row/column of cells is closed.
inline CellCorners cellCorners(const core::GridGeometry& g, const core::Point2& p) {
    const core::Point2 q = g.toGrid(p);
    const double x = std::clamp(q.x(), 0.0, double(g.width - 1));
    const double y = std::clamp(q.y(), 0.0, double(g.height - 1));
    CellCorners c;
    c.col0 = std::min(int(std::floor(x)), std::max(g.width - 2, 0));
    c.row0 = std::min(int(std::floor(y)), std::max(g.height - 2, 0));
    c.fx = x - c.col0;
    c.fy = y - c.row0;
    const int c1 = std::min(c.col0 + 1, g.width - 1), r1 = std::min(c.row0 + 1, g.height - 1);
    const int rows[2] = {c.row0, r1}, cols[2] = {c.col0, c1};
    for (int a = 0; a < (r1 != c.row0 ? 2 : 1); ++a)
        for (int b = 0; b < (c1 != c.col0 ? 2 : 1); ++b) c.node[c.count++] = g.index(rows[a], cols[b]);
    return c;
}

/// Node nearest to `p` (clamped into the grid).
inline std::size_t nearestNode(const core::GridGeometry& g, const core::Point2& p) {
    const core::Point2 q = g.toGrid(p);
    const int col = std::clamp(int(std::lround(q.x())), 0, g.width - 1);
    const int row = std::clamp(int(std::lround(q.y())), 0, g.height - 1);
    return g.index(row, col);
}

}  // namespace riemesh::fastmarch
