#pragma once
/// \file quality_picture.hpp
/// A picture of a mesh quality report (core/mesh_quality.hpp) for people: one histogram
/// panel per figure (q, smallest angle, largest angle, metric edge length with the
/// [L / sqrt 2, L sqrt 2] band shaded, radius-edge ratio, interior valence), each titled with
/// its min / mean / max.

#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/imaging/picture_options.hpp"

#include <opencv2/core.hpp>

#include <string>

namespace riemesh::imaging {

/// Renders the six histograms as an 8-bit BGR picture (3 panels by 2). Throws
/// core::InputError when the panel size is below the minimum.
cv::Mat renderQualityHistograms(const core::QualityReport& report, const QualityPictureOptions& options = {});

}  // namespace riemesh::imaging
