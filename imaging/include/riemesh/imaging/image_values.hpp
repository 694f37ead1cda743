#pragma once
/// \file image_values.hpp
/// The numeric form of an input image that metrics, fits and quality measures work on.
///
/// Conventions (documented once, used everywhere in imaging/):
/// - values are floats on the 8-bit scale [0, 255] whatever the input depth: 8-bit input is taken
///   as is, 16-bit input is divided by 257 (65535 -> 255), so PSNR is always `10 log10(255^2/MSE)`;
/// - channels keep OpenCV's order (grey, or B, G, R); an alpha channel (grey+alpha or BGRA) is either
///   composited on white (`value = a * c + (1 - a) * 255`, the default: what a browser shows) or
///   dropped (AlphaMode);
/// - pixel [row i, column j] is the physical point x = j, y = i (pixel-centre convention).

#include <opencv2/core.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace riemesh::imaging {

/// What to do with an alpha channel.
enum class AlphaMode {
    CompositeOnWhite,  ///< blend the colour on a white background (default)
    Drop,              ///< ignore alpha, keep the colour channels as stored
};

/// An image as float values on the 8-bit scale, channels interleaved per pixel.
struct ImageValues {
    int width = 0;            ///< columns, pixels
    int height = 0;           ///< rows, pixels
    int channels = 0;         ///< 1 (grey) or 3 (B, G, R)
    std::vector<float> data;  ///< data[(row * width + col) * channels + k], in [0, 255]

    std::size_t pixelCount() const { return std::size_t(width) * std::size_t(height); }
    float at(int row, int col, int k) const {
        return data[(std::size_t(row) * std::size_t(width) + std::size_t(col)) * std::size_t(channels) +
                    std::size_t(k)];
    }
    float& at(int row, int col, int k) {
        return data[(std::size_t(row) * std::size_t(width) + std::size_t(col)) * std::size_t(channels) +
                    std::size_t(k)];
    }
};

struct ImageValuesOptions {
    AlphaMode alpha = AlphaMode::CompositeOnWhite;  ///< treatment of an alpha channel
    std::string what = "image";                     ///< name of the input in error messages (e.g. the file)
};

/// Converts an 8- or 16-bit image with 1 to 4 channels (grey, grey+alpha, BGR, BGRA).
/// Throws core::InputError naming `options.what` for an empty image, an unsupported depth
/// or channel count.
ImageValues toImageValues(const cv::Mat& image, const ImageValuesOptions& options = {});

/// Luma of every pixel (`0.114 B + 0.587 G + 0.299 R`, or the grey value), on the 8-bit scale:
/// a single-channel CV_32F matrix. Used by the metrics of colour images where a scalar is needed.
cv::Mat lumaOf(const ImageValues& values);

/// Channel k as a single-channel CV_32F matrix (a copy).
cv::Mat channelOf(const ImageValues& values, int k);

/// Rounds (halves away from zero) and clamps to an 8-bit image with the same channels (CV_8UC1
/// or CV_8UC3), on `threads` threads (fixed chunks: the same bytes whatever the count).
cv::Mat toMat8(const ImageValues& values, int threads = 1);

}  // namespace riemesh::imaging
