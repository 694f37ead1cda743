#include "riemesh/imaging/image_values.hpp"

#include "parallel.hpp"

#include "riemesh/core/error.hpp"

#include <algorithm>
#include <cmath>

namespace riemesh::imaging {

namespace {

/// Reads one sample of `image` at (row, col, channel k) on the 8-bit scale.
inline float sampleAt(const cv::Mat& image, int row, int col, int k, int cn) {
    if (image.depth() == CV_8U) return float(image.ptr<unsigned char>(row)[col * cn + k]);
    return float(image.ptr<unsigned short>(row)[col * cn + k]) / 257.0f;
}

}  // namespace

ImageValues toImageValues(const cv::Mat& image, const ImageValuesOptions& options) {
    if (image.empty() || image.cols < 1 || image.rows < 1)
        throw core::InputError(options.what + ": the image is empty");
    if (image.dims != 2) throw core::InputError(options.what + ": expected a 2D image");
    if (image.depth() != CV_8U && image.depth() != CV_16U)
        throw core::InputError(options.what + ": unsupported sample depth (only 8- and 16-bit integer images)");
    const int cn = image.channels();
    if (cn < 1 || cn > 4) throw core::InputError(options.what + ": unsupported channel count " + std::to_string(cn));
    const bool hasAlpha = cn == 2 || cn == 4;
    const int colour = hasAlpha ? cn - 1 : cn;
    ImageValues v;
    v.width = image.cols;
    v.height = image.rows;
    v.channels = colour;
    v.data.resize(v.pixelCount() * std::size_t(colour));
    for (int r = 0; r < image.rows; ++r)
        for (int c = 0; c < image.cols; ++c) {
            const float a = hasAlpha && options.alpha == AlphaMode::CompositeOnWhite
                                ? sampleAt(image, r, c, cn - 1, cn) / 255.0f
                                : 1.0f;
            for (int k = 0; k < colour; ++k) v.at(r, c, k) = a * sampleAt(image, r, c, k, cn) + (1.0f - a) * 255.0f;
        }
    return v;
}

cv::Mat lumaOf(const ImageValues& values) {
    cv::Mat out(values.height, values.width, CV_32F);
    for (int r = 0; r < values.height; ++r) {
        float* row = out.ptr<float>(r);
        for (int c = 0; c < values.width; ++c)
            row[c] = values.channels == 1
                         ? values.at(r, c, 0)
                         : 0.114f * values.at(r, c, 0) + 0.587f * values.at(r, c, 1) + 0.299f * values.at(r, c, 2);
    }
    return out;
}

cv::Mat channelOf(const ImageValues& values, int k) {
    cv::Mat out(values.height, values.width, CV_32F);
    for (int r = 0; r < values.height; ++r) {
        float* row = out.ptr<float>(r);
        for (int c = 0; c < values.width; ++c) row[c] = values.at(r, c, k);
    }
    return out;
}

cv::Mat toMat8(const ImageValues& values, int threads) {
    cv::Mat out(values.height, values.width, CV_8UC(values.channels));
    const std::size_t n = values.data.size();
    unsigned char* px = out.ptr<unsigned char>(0);  // continuous: freshly allocated, same order as data
    const float* in = values.data.data();
    detail::parallelChunks(n, std::size_t(1) << 18, threads, [&](std::size_t, std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            // std::round(clamp(x)) without the call: the integer part plus one from a half up
            const float x = std::clamp(in[i], 0.0f, 255.0f), t = float(int(x));
            px[i] = static_cast<unsigned char>(int(t) + (x - t >= 0.5f ? 1 : 0));
        }
    });
    return out;
}

}  // namespace riemesh::imaging
