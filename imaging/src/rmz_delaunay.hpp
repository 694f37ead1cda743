#pragma once
/// \file rmz_delaunay.hpp (private)
/// The triangulation of the .rmz format (docs/rmz-format.md, "Triangulation"): the Delaunay
/// triangulation of points of the integer pixel lattice inside the rectangle
/// [0, width-1] x [0, height-1] whose four corners are always vertices. Predicates are exact
/// integer arithmetic (orientation in 64 bits, in-circle in 128 bits), and co-circular points are
/// resolved by a fixed rule: of the two diagonals of a convex quadrilateral whose four corners lie
/// on one circle, the triangulation uses the one that does not end at the corner of largest raster
/// index (y * width + x). This is the Delaunay triangulation of the points lifted to the paraboloid
/// with the point of larger raster index raised infinitesimally higher ("simulation of
/// simplicity"), so it is unique: every insertion order gives the same triangles.

#include <array>
#include <cstdint>
#include <vector>

namespace riemesh::imaging::detail {

/// A pixel-lattice point: column x, row y.
struct LatticePoint {
    std::int32_t x = 0, y = 0;
};

/// Incremental Delaunay triangulation (Lawson flips after each insertion) on the pixel lattice.
class LatticeDelaunay {
public:
    /// The two triangles of the rectangle's corners (vertices 0..3: (0,0), (w-1,0), (w-1,h-1),
    /// (0,h-1)). Throws std::invalid_argument unless 2 <= width, height <= 32768.
    LatticeDelaunay(int width, int height);

    /// Inserts the lattice point (x, y) and returns its vertex index. Throws std::invalid_argument
    /// when it lies outside the rectangle or is already a vertex.
    int insert(int x, int y);

    const std::vector<LatticePoint>& points() const { return pts_; }
    /// Counter-clockwise triangles (vertex indices); their order depends on the insertion order,
    /// the set does not.
    const std::vector<std::array<int, 3>>& triangles() const { return tri_; }
    /// Triangles created or changed by the last insert().
    const std::vector<int>& touched() const { return touched_; }
    /// The vertices adjacent to each vertex, each list sorted by vertex index.
    std::vector<std::vector<int>> adjacency() const;

private:
    std::int64_t orient(int a, int b, int c) const;
    std::int64_t orientPoint(int a, int b, LatticePoint p) const;
    /// True when the edge opposite corner 0 of triangle t must be flipped.
    bool mustFlip(int t, int d) const;
    int locate(LatticePoint p) const;
    void splitTriangle(int t, int p);
    void splitEdge(int t, int k, int p);
    void flip(int t);
    void legalize(std::vector<int>& stack);
    int indexIn(int t, int v) const;
    void relink(int t, int from, int to);
    void rotate(int t, int k);

    int width_;
    std::vector<LatticePoint> pts_;
    std::vector<std::array<int, 3>> tri_;
    std::vector<std::array<int, 3>> nbr_;  ///< nbr_[t][k]: triangle across the edge opposite corner k, -1 = none
    std::vector<int> touched_;
    int last_ = 0;
};

}  // namespace riemesh::imaging::detail
