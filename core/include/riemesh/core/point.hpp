#pragma once
/// \file point.hpp
/// Physical 2D points and vectors. Positions in every riemesh API are physical
/// coordinates in double precision, never raw grid indices.

#include <Eigen/Core>

namespace riemesh::core {

/// A point or vector in the plane, physical coordinates.
using Point2 = Eigen::Vector2d;

/// z-component of the cross product (b - a) x (c - a): twice the signed area of abc,
/// positive when a, b, c are counter-clockwise.
inline double orient2d(const Point2& a, const Point2& b, const Point2& c) {
    return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

}  // namespace riemesh::core
