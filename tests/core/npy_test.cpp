#include "riemesh/core/error.hpp"
#include "riemesh/core/npy.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

using namespace riemesh::core;
namespace fs = std::filesystem;

namespace {

template <class T>
Grid2<T> ramp(int w, int h) {
    GridGeometry g;
    g.width = w;
    g.height = h;
    Grid2<T> grid(g);
    for (std::size_t i = 0; i < grid.size(); ++i) grid[i] = T(i % 250) + T(1);
    return grid;
}

template <class T>
void roundTrip(NpyType type) {
    const Grid2<T> g = ramp<T>(5, 3);
    std::ostringstream out;
    writeNpy(out, g);
    const std::string bytes = out.str();
    EXPECT_EQ((bytes.size() - g.size() * sizeof(T)) % 64, 0u);  // header padded to 64 bytes
    const NpyArray a = parseNpy(bytes, "mem.npy");
    EXPECT_EQ(a.type, type);
    EXPECT_EQ(a.shape, (std::vector<std::size_t>{3, 5}));
    ASSERT_EQ(a.values.size(), g.size());
    for (std::size_t i = 0; i < g.size(); ++i) EXPECT_EQ(a.values[i], double(g[i]));
}

}  // namespace

TEST(Npy, RoundTripEveryType) {
    roundTrip<double>(NpyType::Float64);
    roundTrip<float>(NpyType::Float32);
    roundTrip<std::int32_t>(NpyType::Int32);
    roundTrip<std::uint8_t>(NpyType::UInt8);
}

TEST(Npy, ScalarFieldAsSpeedOrCost) {
    const Grid2<double> g = ramp<double>(4, 2);
    std::ostringstream out;
    writeNpy(out, g);
    const NpyArray a = parseNpy(out.str(), "w.npy");
    const MetricField speed = npyToMetric(a, {1, 2}, 0.5, ScalarKind::Speed, "w.npy");
    const MetricField cost = npyToMetric(a, {1, 2}, 0.5, ScalarKind::Cost, "w.npy");
    EXPECT_EQ(speed.geometry().width, 4);
    EXPECT_EQ(speed.geometry().height, 2);
    EXPECT_EQ(speed.geometry().origin, Point2(1, 2));
    EXPECT_EQ(speed.geometry().spacing, 0.5);
    // Element [row 1, col 2] holds 1 + 6 = 7.
    EXPECT_NEAR(speed.node(1, 2).m11, 1.0 / 49.0, 1e-15);
    EXPECT_NEAR(cost.node(1, 2).m11, 49.0, 1e-12);
    // Position of [row 1, col 2]: origin + (2, 1) * spacing.
    EXPECT_EQ(speed.geometry().position(1, 2), Point2(2, 2.5));
}

TEST(Npy, MetricRoundTripThroughAFile) {
    GridGeometry g;
    g.width = 3;
    g.height = 2;
    g.origin = {-1, 4};
    g.spacing = 2;
    const MetricField m = MetricField::fromSizes(g, 1.0, 0.1, 0.3);
    const fs::path p = fs::temp_directory_path() / "riemesh_npy_test_metric.npy";
    writeMetricNpy(p.string(), m);
    const MetricField back = readMetricNpy(p.string(), g.origin, g.spacing, ScalarKind::Speed);
    EXPECT_EQ(back.geometry(), g);
    for (std::size_t i = 0; i < g.size(); ++i) EXPECT_EQ(back.node(i), m.node(i));
    fs::remove(p);
}

TEST(Npy, VersionTwoHeaderAndDoubleQuotes) {
    std::string dict = "{\"descr\": \"<f4\", \"fortran_order\": False, \"shape\": (1, 2)}\n";
    std::string bytes = std::string("\x93NUMPY\x02\x00", 8);
    const std::uint32_t len = std::uint32_t(dict.size());
    bytes.append(reinterpret_cast<const char*>(&len), 4);
    bytes += dict;
    const float v[2] = {1.5f, -2.0f};
    bytes.append(reinterpret_cast<const char*>(v), sizeof v);
    const NpyArray a = parseNpy(bytes, "v2.npy");
    EXPECT_EQ(a.values, (std::vector<double>{1.5, -2.0}));
}

TEST(Npy, ErrorsNameTheFile) {
    try {
        parseNpy(std::string("\x93NUMPY\x01\x00\x05\x00{'de", 15), "short.npy");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("short.npy: ", 0), 0u) << e.what();
    }
    EXPECT_THROW(readNpy("/nonexistent/x.npy"), InputError);
    // Wrong trailing size: one byte too many.
    std::ostringstream out;
    writeNpy(out, ramp<double>(2, 2));
    EXPECT_THROW(parseNpy(out.str() + "x", "long.npy"), InputError);
    // A 2D array is not a metric when it has 3 axes of the wrong length.
    const NpyArray a{NpyType::Float64, {2, 2, 2}, std::vector<double>(8, 1.0)};
    EXPECT_THROW(npyToMetric(a, {0, 0}, 1, ScalarKind::Cost, "a.npy"), InputError);
}
