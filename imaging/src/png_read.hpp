#pragma once
// PNG decoding with libpng directly, for the layouts heights and pictures usually come in: 8- or
// 16-bit grey, RGB or RGBA without a palette or a transparency chunk. readImage() tries it
// before the codecs plugin, which would load OpenCV's image codecs and, through GDAL, some 140
// shared libraries (about 0.2 s of CPU time before the first pixel). The result is what
// cv::imdecode(IMREAD_UNCHANGED) gives: unchanged depth and channel count, BGR(A) order,
// 16-bit samples in host order, no gamma correction.

#include <opencv2/core.hpp>

#include <cstddef>

namespace riemesh::imaging::detail {

/// Decodes `data` into `image` when it is a PNG of a plain layout, and returns true. Returns
/// false, with `image` empty, for anything else (another format, a palette, grey with alpha, a
/// tRNS chunk, fewer than 8 bits, a damaged file): the caller then decodes with OpenCV, whose
/// verdict and messages stand.
bool readPlainPng(const unsigned char* data, std::size_t size, cv::Mat& image);

}  // namespace riemesh::imaging::detail
