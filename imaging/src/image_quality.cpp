#include "riemesh/imaging/image_quality.hpp"

#include "riemesh/core/error.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace riemesh::imaging {

namespace {

void checkPair(const cv::Mat& a, const cv::Mat& b, const char* what) {
    if (a.empty() || b.empty()) throw core::InputError(std::string(what) + ": empty picture");
    if (a.size() != b.size() || a.channels() != b.channels())
        throw core::InputError(std::string(what) + ": pictures differ in size or channels (" + std::to_string(a.cols) +
                               "x" + std::to_string(a.rows) + "x" + std::to_string(a.channels()) + " vs " +
                               std::to_string(b.cols) + "x" + std::to_string(b.rows) + "x" +
                               std::to_string(b.channels()) + ")");
    if (a.depth() != CV_8U || b.depth() != CV_8U)
        throw core::InputError(std::string(what) + ": 8-bit pictures expected");
}

/// Mean SSIM of two single-channel CV_32F pictures (8-bit values: float sums are exact enough).
double ssimChannel(const cv::Mat& x, const cv::Mat& y) {
    const double c1 = std::pow(0.01 * 255, 2), c2 = std::pow(0.03 * 255, 2);
    const cv::Size win(11, 11);
    const double sigma = 1.5;
    auto blur = [&](const cv::Mat& m) {
        cv::Mat out;
        cv::GaussianBlur(m, out, win, sigma, sigma, cv::BORDER_REFLECT);
        return out;
    };
    const cv::Mat mx = blur(x), my = blur(y), xx = blur(x.mul(x)), yy = blur(y.mul(y)), xy = blur(x.mul(y));
    const int r = (x.rows > 10 && x.cols > 10) ? 5 : 0;  // the border, where the window leaves the image
    double sum = 0;
    for (int i = r; i < x.rows - r; ++i) {
        const float *pmx = mx.ptr<float>(i), *pmy = my.ptr<float>(i), *pxx = xx.ptr<float>(i), *pyy = yy.ptr<float>(i),
                    *pxy = xy.ptr<float>(i);
        for (int j = r; j < x.cols - r; ++j) {
            const double a = pmx[j], b = pmy[j];
            const double sxx = pxx[j] - a * a, syy = pyy[j] - b * b, sxy = pxy[j] - a * b;
            sum += ((2 * a * b + c1) * (2 * sxy + c2)) / ((a * a + b * b + c1) * (sxx + syy + c2));
        }
    }
    return sum / (double(x.rows - 2 * r) * double(x.cols - 2 * r));
}

}  // namespace

double meanSquaredError8(const cv::Mat& reference, const cv::Mat& approximation) {
    checkPair(reference, approximation, "meanSquaredError8");
    double sum = 0;
    const int n = reference.cols * reference.channels();
    for (int r = 0; r < reference.rows; ++r) {
        const unsigned char* a = reference.ptr<unsigned char>(r);
        const unsigned char* b = approximation.ptr<unsigned char>(r);
        for (int i = 0; i < n; ++i) {
            const double d = double(a[i]) - double(b[i]);
            sum += d * d;
        }
    }
    return sum / (double(reference.total()) * reference.channels());
}

double psnr(const cv::Mat& reference, const cv::Mat& approximation) {
    const double mse = meanSquaredError8(reference, approximation);
    if (mse <= 0) return std::numeric_limits<double>::infinity();
    return 10.0 * std::log10(255.0 * 255.0 / mse);
}

double ssim(const cv::Mat& reference, const cv::Mat& approximation) {
    checkPair(reference, approximation, "ssim");
    std::vector<cv::Mat> a, b;
    cv::split(reference, a);
    cv::split(approximation, b);
    double sum = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        cv::Mat x, y;
        a[k].convertTo(x, CV_32F);
        b[k].convertTo(y, CV_32F);
        sum += ssimChannel(x, y);
    }
    return sum / double(a.size());
}

}  // namespace riemesh::imaging
