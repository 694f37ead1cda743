#pragma once
/// \file image_quality.hpp
/// Image quality measures between a reference and an approximation of the same size.
///
/// Both inputs are 8-bit pictures (CV_8UC1 or CV_8UC3, the rounded clamped renderings),
/// so the numbers are what a viewer of the written files sees.
/// - MSE: mean over pixels and channels of the squared difference.
/// - PSNR: `10 log10(255^2 / MSE)` dB; +infinity for identical pictures.
/// - SSIM (Wang et al. 2004): 11 x 11 Gaussian window, sigma 1.5 px, K1 = 0.01, K2 = 0.03, L = 255,
///   mean of the SSIM map over the window positions that fit inside the image ("valid" region; the
///   whole image, reflected at the border, when it is smaller than the window), computed per channel
///   and averaged over channels.

#include <opencv2/core.hpp>

namespace riemesh::imaging {

/// Mean squared error; throws core::InputError on different sizes or channel counts or non-8-bit input.
double meanSquaredError8(const cv::Mat& reference, const cv::Mat& approximation);
/// Peak signal-to-noise ratio in dB (see above).
double psnr(const cv::Mat& reference, const cv::Mat& approximation);
/// Mean structural similarity in [-1, 1] (see above), in one pass over the rows (the window's
/// separable sums per row, nothing the size of the picture held) on `threads` threads; the same
/// bits whatever the thread count.
double ssim(const cv::Mat& reference, const cv::Mat& approximation, int threads = 1);

}  // namespace riemesh::imaging
