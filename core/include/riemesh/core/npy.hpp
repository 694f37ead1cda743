#pragma once
/// \file npy.hpp
/// NumPy `.npy` arrays (format versions 1.0, 2.0 and 3.0) for fields on grids.
///
/// Reading accepts little-endian `<f4`, `<f8`, `<i4` and `|u1`/`<u1`, C order; Fortran order,
/// big-endian data and other types are refused with a clear error. Array element
/// [row i, column j] is the grid node at origin + (j, i) * spacing (the pixel-centre convention).
///
/// Fields: an H x W x 3 array holds a metric, the last axis being (m11, m12, m22); an H x W array
/// holds a scalar field, read as a *cost* w (M = w^2 Id) or a *speed* W (M = W^-2 Id) as the caller says.

#include "riemesh/core/grid.hpp"
#include "riemesh/core/metric_field.hpp"

#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace riemesh::core {

enum class NpyType { Float32, Float64, Int32, UInt8 };

/// A decoded array: values widened to double, C order.
struct NpyArray {
    NpyType type = NpyType::Float64;
    std::vector<std::size_t> shape;
    std::vector<double> values;
};

/// Decodes the bytes of a `.npy` file; `source` names it in errors.
NpyArray parseNpy(std::string_view bytes, const std::string& source);
/// Reads a `.npy` file.
NpyArray readNpy(const std::string& path);

/// An H x W array as a scalar grid with the given placement; throws InputError for other shapes.
Grid2<double> npyToGrid(const NpyArray& a, const Point2& origin, double spacing, const std::string& source);
/// An H x W x 3 array as a metric, or an H x W array as a cost/speed field; validated
/// (the error names the first bad node).
MetricField npyToMetric(const NpyArray& a, const Point2& origin, double spacing, ScalarKind kind,
                        const std::string& source);
/// readNpy + npyToMetric.
MetricField readMetricNpy(const std::string& path, const Point2& origin = {0, 0}, double spacing = 1.0,
                          ScalarKind kind = ScalarKind::Speed);

/// Writes an H x W grid (`<f8`, `<f4`, `<i4` or `|u1`) as `.npy` version 1.0.
void writeNpy(std::ostream& out, const Grid2<double>& g);
void writeNpy(std::ostream& out, const Grid2<float>& g);
void writeNpy(std::ostream& out, const Grid2<std::int32_t>& g);
void writeNpy(std::ostream& out, const Grid2<std::uint8_t>& g);
/// Writes a metric as an H x W x 3 `<f8` array (m11, m12, m22).
void writeMetricNpy(std::ostream& out, const MetricField& m);
/// File versions of the writers above, atomic.
void writeNpy(const std::string& path, const Grid2<double>& g);
void writeNpy(const std::string& path, const Grid2<float>& g);
void writeNpy(const std::string& path, const Grid2<std::int32_t>& g);
void writeNpy(const std::string& path, const Grid2<std::uint8_t>& g);
void writeMetricNpy(const std::string& path, const MetricField& m);

}  // namespace riemesh::core
