#pragma once
/// \file render.hpp
/// Rasterising a piecewise-linear (Gouraud) image approximation at the input size, and the
/// flat colours (mean colour per triangle) used by SVG drawings.

#include "riemesh/core/trimesh.hpp"
#include "riemesh/imaging/image_values.hpp"
#include "riemesh/imaging/pixel_map.hpp"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace riemesh::imaging {

/// The PL function with vertex values `values` (vertex-major, `channels` per vertex) at every pixel
/// centre of `map`, unrounded. Pixels no triangle covers get `background`.
ImageValues renderPiecewiseLinear(const core::TriMesh& mesh, const PixelMap& map, const std::vector<double>& values,
                                  int channels, float background = 0.0f);

/// The same as an 8-bit picture (each value rounded and clamped to [0, 255]: toMat8 of
/// renderPiecewiseLinear, without the float image in between); uncovered pixels are 0.
/// `threads` > 1 shares the rows among threads (same result).
cv::Mat renderPiecewiseLinear8(const core::TriMesh& mesh, const PixelMap& map, const std::vector<double>& values,
                               int channels, int threads = 1);

/// Same from the mesh's own attributes (attributeCount = 1 or 3), as an 8-bit picture (rounded,
/// clamped; CV_8UC1 or CV_8UC3 in BGR order) of width x height pixels.
cv::Mat renderMesh(const core::TriMesh& mesh, int width, int height);

/// Mean PL value over each triangle's area (the mean of its corner values), as CSS colours
/// "#rrggbb" for SVG fills. Values are vertex-major BGR (3 channels) or grey (1 channel).
std::vector<std::string> flatTriangleColours(const core::TriMesh& mesh, const std::vector<double>& values,
                                             int channels);

}  // namespace riemesh::imaging
