#pragma once
/// \file rectangle_sides.hpp
/// Private: the nearest point, in a metric, of a side of the grid rectangle.

#include "riemesh/core/grid.hpp"
#include "riemesh/core/tensor.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace riemesh::refine::detail {

/// Foot of p on a side of the node rectangle of g (0 bottom row, 1 right column, 2 top row,
/// 3 left column) in the constant metric m: the side node nearest the point of the side's line
/// closest to p in m, and that metric distance (to the line).
struct SideFoot {
    std::size_t node = 0;
    double distance = 0;  ///< metric length units
};

inline SideFoot sideFoot(const core::GridGeometry& g, const core::Point2& p, int side, const core::Tensor2& m) {
    const core::Point2 q = g.toGrid(p);
    const double det = m.det();
    SideFoot f;
    if (side == 0 || side == 2) {  // horizontal side: minimise over x
        const double dy = (side == 0 ? q.y() : q.y() - (g.height - 1)) * g.spacing;
        const double x = q.x() + (m.m12 * dy / m.m11) / g.spacing;
        const int c = std::clamp(int(std::lround(x)), 0, g.width - 1);
        f.node = g.index(side == 0 ? 0 : g.height - 1, c);
        f.distance = std::abs(dy) * std::sqrt(std::max(det / m.m11, 0.0));
    } else {  // vertical side: minimise over y
        const double dx = (side == 3 ? q.x() : q.x() - (g.width - 1)) * g.spacing;
        const double y = q.y() + (m.m12 * dx / m.m22) / g.spacing;
        const int r = std::clamp(int(std::lround(y)), 0, g.height - 1);
        f.node = g.index(r, side == 3 ? 0 : g.width - 1);
        f.distance = std::abs(dx) * std::sqrt(std::max(det / m.m22, 0.0));
    }
    return f;
}

}  // namespace riemesh::refine::detail
