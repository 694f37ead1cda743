#include "riemesh/imaging/image_quality.hpp"
#include "riemesh/core/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

using namespace riemesh;

TEST(ImageQuality, PsnrOfAKnownError) {
    cv::Mat a(8, 8, CV_8UC1, cv::Scalar(100)), b(8, 8, CV_8UC1, cv::Scalar(104));  // MSE 16
    EXPECT_DOUBLE_EQ(imaging::meanSquaredError8(a, b), 16.0);
    EXPECT_NEAR(imaging::psnr(a, b), 10 * std::log10(255.0 * 255.0 / 16.0), 1e-12);
    EXPECT_TRUE(std::isinf(imaging::psnr(a, a)));
    // Colour: MSE averaged over channels (only one channel differs by 6: MSE = 36 / 3 = 12).
    cv::Mat c(4, 4, CV_8UC3, cv::Scalar(10, 20, 30)), d(4, 4, CV_8UC3, cv::Scalar(10, 26, 30));
    EXPECT_DOUBLE_EQ(imaging::meanSquaredError8(c, d), 12.0);
}

TEST(ImageQuality, SsimIsOneForIdenticalAndDropsWithNoise) {
    cv::Mat a(64, 64, CV_8UC1);
    for (int r = 0; r < 64; ++r)
        for (int c = 0; c < 64; ++c) a.at<unsigned char>(r, c) = static_cast<unsigned char>((r * 3 + c * 2) % 256);
    EXPECT_NEAR(imaging::ssim(a, a), 1.0, 1e-9);
    cv::Mat noise(64, 64, CV_8UC1), small, large;
    cv::randu(noise, 0, 20);
    cv::add(a, noise, small);
    cv::randu(noise, 0, 120);
    cv::add(a, noise, large);
    const double s1 = imaging::ssim(a, small), s2 = imaging::ssim(a, large);
    EXPECT_LT(s1, 1.0);
    EXPECT_LT(s2, s1);
    EXPECT_GT(s2, -1.0);
}

TEST(ImageQuality, MismatchThrows) {
    EXPECT_THROW(imaging::psnr(cv::Mat(4, 4, CV_8UC1), cv::Mat(4, 5, CV_8UC1)), core::InputError);
    EXPECT_THROW(imaging::psnr(cv::Mat(4, 4, CV_8UC1), cv::Mat(4, 4, CV_8UC3)), core::InputError);
    EXPECT_THROW(imaging::ssim(cv::Mat(4, 4, CV_16UC1), cv::Mat(4, 4, CV_16UC1)), core::InputError);
}

namespace {

/// SSIM from whole-picture OpenCV filters (the textbook recipe), the reference for the one-pass sums.
double ssimByWholePictures(const cv::Mat& ref, const cv::Mat& approx) {
    std::vector<cv::Mat> a, b;
    cv::split(ref, a);
    cv::split(approx, b);
    const double c1 = std::pow(0.01 * 255, 2), c2 = std::pow(0.03 * 255, 2);
    double total = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        cv::Mat x, y;
        a[k].convertTo(x, CV_64F);
        b[k].convertTo(y, CV_64F);
        auto blur = [](const cv::Mat& m) {
            cv::Mat out;
            cv::GaussianBlur(m, out, cv::Size(11, 11), 1.5, 1.5, cv::BORDER_REFLECT);
            return out;
        };
        const cv::Mat mx = blur(x), my = blur(y), xx = blur(x.mul(x)), yy = blur(y.mul(y)), xy = blur(x.mul(y));
        const int r = (x.rows > 10 && x.cols > 10) ? 5 : 0;
        double sum = 0;
        for (int i = r; i < x.rows - r; ++i)
            for (int j = r; j < x.cols - r; ++j) {
                const double p = mx.at<double>(i, j), q = my.at<double>(i, j);
                const double sxx = xx.at<double>(i, j) - p * p, syy = yy.at<double>(i, j) - q * q,
                             sxy = xy.at<double>(i, j) - p * q;
                sum += ((2 * p * q + c1) * (2 * sxy + c2)) / ((p * p + q * q + c1) * (sxx + syy + c2));
            }
        total += sum / (double(x.rows - 2 * r) * double(x.cols - 2 * r));
    }
    return total / double(a.size());
}

}  // namespace

// The one-pass SSIM matches the whole-picture recipe (double precision there) on grey and
// colour pictures, larger and smaller than the window, and gives the same bits on 1 and 2 threads.
TEST(ImageQuality, OnePassSsimMatchesWholePictureFilters) {
    cv::RNG rng(7);
    for (const cv::Size size : {cv::Size(71, 53), cv::Size(9, 7), cv::Size(12, 40)}) {
        for (int type : {CV_8UC1, CV_8UC3}) {
            cv::Mat a(size, type), b;
            rng.fill(a, cv::RNG::UNIFORM, 0, 256);
            cv::GaussianBlur(a, a, cv::Size(5, 5), 1.2);
            cv::Mat noise(size, type);
            rng.fill(noise, cv::RNG::NORMAL, 0, 12);
            cv::add(a, noise, b);
            const double one = imaging::ssim(a, b, 1);
            EXPECT_NEAR(one, ssimByWholePictures(a, b), 2e-5) << size << " type " << type;
            EXPECT_EQ(imaging::ssim(a, b, 2), one);
            EXPECT_LT(one, 0.99);
        }
    }
}
