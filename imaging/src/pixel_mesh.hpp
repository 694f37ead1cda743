#pragma once
/// \file pixel_mesh.hpp (private)
/// An editable triangle mesh of an image's pixel rectangle that knows which pixels each triangle
/// holds: edge flips and triangle splits keep the pixel lists current, so the squared error of
/// a local change is evaluated on the few pixels it touches (data-dependent triangulation).

#include "riemesh/core/trimesh.hpp"
#include "riemesh/imaging/image_values.hpp"
#include "riemesh/imaging/pixel_map.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace riemesh::imaging::detail {

class PixelMesh {
public:
    /// `map` must be rasterizeMesh(mesh, image.width, image.height); values vertex-major.
    PixelMesh(const core::TriMesh& mesh, const PixelMap& map, const ImageValues& image, std::vector<double> values);

    int triangleCount() const { return int(tri_.size()); }
    int vertexCount() const { return int(pos_.size()); }
    const std::vector<double>& values() const { return values_; }
    void setValues(std::vector<double> v) { values_ = std::move(v); }

    /// Squared error of triangle t's pixels (summed over channels).
    double triangleError(int t) const;
    /// Flips the edge k of triangle t (corner k to k+1) when the quad is convex, both new triangles
    /// have twice-area >= minDoubleArea and the squared error drops by more than minGain.
    /// Returns the error decrease (0 when not flipped).
    double tryFlip(int t, int k, double minGain, double minDoubleArea);
    /// The pixel of largest squared residual strictly inside t whose split keeps twice-areas >=
    /// minDoubleArea; -1 when there is none.
    long worstInteriorPixel(int t, double minDoubleArea) const;
    /// Splits triangle t at pixel centre `pixel` into three; the new vertex takes the image value.
    /// Returns the new vertex index.
    int splitAtPixel(int t, long pixel);
    /// Triangles around the three edges created by the last split (t and the two new slots).
    std::array<int, 3> lastSplit() const { return lastSplit_; }

    /// Applies edge flips in sweeps until none gains (or maxFlips); returns the number of flips.
    std::size_t flipSweep(std::vector<std::array<int, 2>> queue, double minGain, double minDoubleArea,
                          std::size_t maxFlips);
    /// Every interior edge once, as (triangle, corner) pairs.
    std::vector<std::array<int, 2>> interiorEdges() const;

    core::TriMesh toTriMesh() const;
    PixelMap toPixelMap() const;

private:
    double pixelError(long p, int t) const;
    /// Index of the triangle among `cands` that contains pixel p (the best one numerically).
    int owner(long p, const int* cands, int n) const;
    void replaceNeighbour(int x, int p, int q, int with);
    void pushEdges(int t, std::vector<std::array<int, 2>>& queue) const;

    const ImageValues& image_;
    std::vector<core::Point2> pos_;
    std::vector<std::array<int, 3>> tri_;
    std::vector<std::array<int, 3>> nbr_;  ///< nbr_[t][k]: triangle across edge (corner k, corner k+1), -1 = boundary
    std::vector<std::vector<std::uint32_t>> pix_;
    std::vector<double> values_;
    std::array<int, 3> lastSplit_{-1, -1, -1};
};

}  // namespace riemesh::imaging::detail
