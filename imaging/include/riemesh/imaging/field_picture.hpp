#pragma once
/// \file field_picture.hpp
/// Pictures of scalar fields on grids for people: a colour-mapped distance map with
/// iso-distance lines, Voronoi cell boundaries from a label map, and overlays
/// (geodesic paths, points).
///
/// Picture orientation follows images: row 0 (smallest y) at the top, x to the right.

#include "riemesh/core/grid.hpp"
#include "riemesh/core/point.hpp"
#include "riemesh/imaging/picture_options.hpp"

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace riemesh::imaging {

/// Renders `field` (non-finite values shown in dark grey) as an 8-bit BGR picture.
/// `labels` is optional (nullptr); when given it must have the field's geometry.
/// Throws core::InputError on mismatched geometry or an empty grid.
cv::Mat renderField(const core::Grid2<double>& field, const core::Grid2<std::int32_t>* labels,
                    const FieldOverlay& overlay = {}, const FieldPictureOptions& options = {});

}  // namespace riemesh::imaging
