#include "riemesh/imaging/image_quality.hpp"
#include "riemesh/core/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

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
