#pragma once
/// \file picture_options.hpp
/// What the pictures of field_picture.hpp and quality_picture.hpp draw, without OpenCV: code
/// that only asks for a picture (the command line's non-image commands) includes this header
/// and never loads OpenCV itself.

#include "riemesh/core/point.hpp"

#include <string>
#include <vector>

namespace riemesh::imaging {

/// How renderField (field_picture.hpp) lays the picture out.
struct FieldPictureOptions {
    int longSidePx = 800;         ///< length of the picture's longer side, pixels (at least the grid size)
    int isoLines = 20;            ///< iso-distance lines, evenly spaced over [0, largest finite value]; 0 = none
    bool labelBoundaries = true;  ///< draw the boundaries between label regions (Voronoi cells) in white
    /// Draw +y upwards (physical domains, as in the SVG output) instead of downwards (image rows).
    bool yUp = false;
};

/// What to draw over the field, in physical coordinates of the field's grid.
struct FieldOverlay {
    std::vector<std::vector<core::Point2>> paths;  ///< polylines, drawn in red
    std::vector<core::Point2> points;              ///< markers (e.g. sources), black with a white ring
};

/// How renderQualityHistograms (quality_picture.hpp) lays the panels out.
struct QualityPictureOptions {
    int panelWidthPx = 380;   ///< width of one histogram panel, pixels (>= 160)
    int panelHeightPx = 240;  ///< height of one panel, pixels (>= 120)
    double targetLength = 1;  ///< target edge length L in the metric (metric length units), for the shaded band
    std::string title;        ///< line above the panels (e.g. the mesh's name); empty = none
};

}  // namespace riemesh::imaging
