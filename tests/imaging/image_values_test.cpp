#include "riemesh/imaging/image_values.hpp"
#include "riemesh/core/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>

using namespace riemesh;

TEST(ImageValues, Grey8And16BitShareTheScale) {
    cv::Mat g8(2, 3, CV_8UC1, cv::Scalar(200));
    cv::Mat g16(2, 3, CV_16UC1, cv::Scalar(200 * 257));
    const auto a = imaging::toImageValues(g8), b = imaging::toImageValues(g16);
    EXPECT_EQ(a.channels, 1);
    EXPECT_EQ(a.width, 3);
    EXPECT_EQ(a.height, 2);
    EXPECT_FLOAT_EQ(a.at(1, 2, 0), 200.f);
    EXPECT_FLOAT_EQ(b.at(1, 2, 0), 200.f);
}

TEST(ImageValues, AlphaCompositedOnWhiteOrDropped) {
    cv::Mat bgra(1, 2, CV_8UC4);
    bgra.at<cv::Vec4b>(0, 0) = {0, 100, 200, 0};    // fully transparent
    bgra.at<cv::Vec4b>(0, 1) = {0, 100, 200, 255};  // opaque
    const auto w = imaging::toImageValues(bgra);
    EXPECT_EQ(w.channels, 3);
    EXPECT_FLOAT_EQ(w.at(0, 0, 0), 255.f);
    EXPECT_FLOAT_EQ(w.at(0, 0, 2), 255.f);
    EXPECT_FLOAT_EQ(w.at(0, 1, 1), 100.f);
    imaging::ImageValuesOptions drop;
    drop.alpha = imaging::AlphaMode::Drop;
    const auto d = imaging::toImageValues(bgra, drop);
    EXPECT_FLOAT_EQ(d.at(0, 0, 1), 100.f);
    cv::Mat ga(1, 1, CV_16UC2, cv::Scalar(0, 65535 / 2));  // grey 0, half transparent
    const auto h = imaging::toImageValues(ga);
    EXPECT_EQ(h.channels, 1);
    EXPECT_NEAR(h.at(0, 0, 0), 127.5f, 0.1f);
}

TEST(ImageValues, LumaAndRoundTrip) {
    cv::Mat bgr(1, 1, CV_8UC3, cv::Scalar(10, 20, 30));
    const auto v = imaging::toImageValues(bgr);
    EXPECT_NEAR(imaging::lumaOf(v).at<float>(0, 0), 0.114f * 10 + 0.587f * 20 + 0.299f * 30, 1e-4);
    const cv::Mat back = imaging::toMat8(v);
    EXPECT_EQ(back.type(), CV_8UC3);
    EXPECT_EQ(back.at<cv::Vec3b>(0, 0), cv::Vec3b(10, 20, 30));
}

TEST(ImageValues, BadInputsThrow) {
    EXPECT_THROW(imaging::toImageValues(cv::Mat()), core::InputError);
    EXPECT_THROW(imaging::toImageValues(cv::Mat(2, 2, CV_32FC1, cv::Scalar(0))), core::InputError);
    try {
        imaging::ImageValuesOptions o;
        o.what = "photo.png";
        imaging::toImageValues(cv::Mat(), o);
        FAIL();
    } catch (const core::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("photo.png"), std::string::npos);
    }
}

// toMat8 rounds halves away from zero and clamps, exactly as std::round then clamping would,
// on values near the halves, outside [0, 255] and large enough for several chunks, on 1 and 2 threads.
TEST(ImageValues, ToMat8RoundsLikeStdRound) {
    imaging::ImageValues v;
    v.width = 700, v.height = 400, v.channels = 3;
    v.data.resize(std::size_t(v.width) * std::size_t(v.height) * 3);
    const float special[] = {-3.f,
                             -0.5f,
                             -0.49999997f,
                             0.f,
                             0.49999997f,
                             0.5f,
                             1.5f,
                             2.5f,
                             127.5f,
                             254.49998f,
                             254.5f,
                             255.f,
                             255.4f,
                             300.f,
                             std::nextafter(0.5f, 1.f),
                             std::nextafter(12.5f, 0.f)};
    for (std::size_t i = 0; i < v.data.size(); ++i)
        v.data[i] = i < std::size(special) ? special[i] : float((i * 7919) % 26000) / 100.f - 2.f;
    const cv::Mat one = imaging::toMat8(v, 1), two = imaging::toMat8(v, 2);
    ASSERT_TRUE(one.isContinuous());
    for (std::size_t i = 0; i < v.data.size(); ++i)
        ASSERT_EQ(int(one.data[i]), int(std::clamp(std::round(v.data[i]), 0.0f, 255.0f))) << "value " << v.data[i];
    EXPECT_EQ(cv::norm(one, two, cv::NORM_INF), 0.0);
}
