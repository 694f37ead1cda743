#pragma once
/// \file pixel_map.hpp
/// Which triangle of a planar mesh each pixel centre lies in, with its barycentric weights.
///
/// Pixel [row i, column j] is the point (x = j, y = i). Every triangle's bounding box of pixel
/// centres is scanned with barycentric tests; a pixel centre on a shared edge or vertex goes to
/// the first triangle (lowest index) that contains it, so every covered pixel belongs to exactly
/// one triangle. The map is the common ground of fitting, rendering and mesh optimisation.

#include "riemesh/core/point.hpp"
#include "riemesh/core/trimesh.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace riemesh::imaging {

/// Barycentric coordinates of p in triangle abc (w0 for a, w1 for b, w2 for c); the triangle
/// must not be degenerate.
std::array<double, 3> barycentric(const core::Point2& a, const core::Point2& b, const core::Point2& c,
                                  const core::Point2& p);

/// Tolerance of the inside test, in barycentric units (pixel centres on an edge count as inside).
inline constexpr double kInsideTolerance = 1e-9;

struct PixelMap {
    int width = 0;                              ///< image columns, pixels
    int height = 0;                             ///< image rows, pixels
    std::vector<std::int32_t> triangle;         ///< per pixel (row-major): its triangle, -1 = not covered
    std::vector<std::array<float, 3>> weights;  ///< per pixel: barycentric weights of the triangle's corners
    std::size_t uncovered = 0;                  ///< pixels that no triangle contains
    /// Pixels of each triangle (CSR): the pixels of triangle t are
    /// pixels[start[t]] ... pixels[start[t+1]-1] (row-major pixel indices).
    std::vector<std::uint32_t> start;
    std::vector<std::uint32_t> pixels;

    std::size_t pixelCount() const { return triangle.size(); }
    std::size_t pixelsOf(std::size_t t) const { return start[t + 1] - start[t]; }
};

/// Assigns every pixel centre of a width x height image to the triangle of `mesh` that holds it.
/// Throws core::InputError for a non-positive size or a triangle with an out-of-range vertex.
PixelMap rasterizeMesh(const core::TriMesh& mesh, int width, int height);

/// Calls fn(p, f) for every covered pixel p (row-major index), f[k] = the PL value with vertex
/// values `values` (vertex-major, ch <= 4 per vertex) at p on channel k, k < ch.
/// Only the pixels [begin, end) of the row-major order.
template <class F>
void forEachPlValueIn(const core::TriMesh& mesh, const PixelMap& map, const std::vector<double>& values, std::size_t ch,
                      std::size_t begin, std::size_t end, F&& fn) {
    double f[4];
    for (std::size_t p = begin; p < end; ++p) {
        const std::int32_t t = map.triangle[p];
        if (t < 0) continue;
        const auto& tri = mesh.triangles[std::size_t(t)];
        const auto& w = map.weights[p];
        for (std::size_t k = 0; k < ch; ++k)
            f[k] = w[0] * values[std::size_t(tri[0]) * ch + k] + w[1] * values[std::size_t(tri[1]) * ch + k] +
                   w[2] * values[std::size_t(tri[2]) * ch + k];
        fn(p, static_cast<const double*>(f));
    }
}

template <class F>
void forEachPlValue(const core::TriMesh& mesh, const PixelMap& map, const std::vector<double>& values, std::size_t ch,
                    F&& fn) {
    forEachPlValueIn(mesh, map, values, ch, 0, map.triangle.size(), std::forward<F>(fn));
}

/// Recomputes the CSR lists (start, pixels) from `triangle` (after local edits).
void rebuildTrianglePixelLists(PixelMap& map, std::size_t triangleCount);

}  // namespace riemesh::imaging
