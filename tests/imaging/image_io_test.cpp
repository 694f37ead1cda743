#include "riemesh/imaging/image_io.hpp"
#include "riemesh/core/error.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

using namespace riemesh;
namespace fs = std::filesystem;

namespace {
fs::path tempDir() {
    fs::path d = fs::temp_directory_path() / ("riemesh_image_io_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}
}  // namespace

TEST(ImageIO, RoundTripPng8And16Bit) {
    const fs::path d = tempDir();
    for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3}) {
        cv::Mat a(7, 9, type);
        cv::randu(a, 0, type == CV_16UC1 || type == CV_16UC3 ? 65535 : 255);
        const std::string p = (d / "a.png").string();
        imaging::writeImage(p, a);
        const cv::Mat b = imaging::readImage(p);
        ASSERT_EQ(b.type(), a.type());
        EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
    }
    fs::remove_all(d);
}

TEST(ImageIO, ClearErrors) {
    const fs::path d = tempDir();
    EXPECT_THROW(imaging::readImage((d / "missing.png").string()), core::InputError);
    const std::string empty = (d / "empty.png").string();
    std::ofstream(empty).close();
    EXPECT_THROW(imaging::readImage(empty), core::InputError);
    const std::string junk = (d / "junk.png").string();
    std::ofstream(junk) << "this is not a png";
    try {
        imaging::readImage(junk);
        FAIL();
    } catch (const core::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("junk.png"), std::string::npos);
    }
    // Unknown extension: error, and no file left behind.
    const std::string bad = (d / "out.notaformat").string();
    EXPECT_THROW(imaging::writeImage(bad, cv::Mat(2, 2, CV_8UC1, cv::Scalar(0))), core::InputError);
    EXPECT_FALSE(fs::exists(bad));
    fs::remove_all(d);
}
