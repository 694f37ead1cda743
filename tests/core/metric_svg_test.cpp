#include "riemesh/core/error.hpp"
#include "riemesh/core/metric_svg.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <sstream>

using namespace riemesh::core;

namespace {

MeshMetric squareMetric(const Tensor2& t) {
    TriMesh m;
    m.vertices = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return MeshMetric(m, std::vector<Tensor2>(4, t));
}

std::vector<std::smatch> ellipses(const std::string& svg) {
    static const std::regex e(
        R"re(<ellipse cx="([-0-9.]+)" cy="([-0-9.]+)" rx="([-0-9.]+)" ry="([-0-9.]+)" transform="rotate\(([-0-9.]+) )re");
    std::vector<std::smatch> r;
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), e); it != std::sregex_iterator(); ++it)
        r.push_back(*it);
    return r;
}

}  // namespace

TEST(MetricSvg, EllipsesAreTheScaledUnitBalls) {
    // Size 0.4 along 30 degrees, 0.1 across; 2 units of physical width over 200 px (no margin).
    MetricSvgOptions o;
    o.mesh.widthPx = 200;
    o.mesh.marginPx = 0;
    std::ostringstream out;
    writeMetricSvg(out, squareMetric(Tensor2::fromSizes(0.4, 0.1, M_PI / 6)), o);
    const std::string svg = out.str();
    const auto e = ellipses(svg);
    ASSERT_EQ(e.size(), 4u);
    EXPECT_NEAR(std::stod(e[0][3]), 0.5 * 0.4 * 100, 1e-3);  // rx: half the size along e1, in pixels
    EXPECT_NEAR(std::stod(e[0][4]), 0.5 * 0.1 * 100, 1e-3);
    EXPECT_NEAR(std::stod(e[0][5]), -30, 1e-3);  // +y up: SVG turns clockwise
    EXPECT_EQ(std::stod(e[1][1]), 200);          // vertex (2, 0) at the right edge, bottom
    EXPECT_EQ(std::stod(e[1][2]), 200);
    EXPECT_NE(svg.find("<polygon"), std::string::npos);
    o.mesh.yUp = false;
    o.maxEllipses = 2;
    std::ostringstream down;
    writeMetricSvg(down, squareMetric(Tensor2::fromSizes(0.4, 0.1, M_PI / 6)), o);
    const auto d = ellipses(down.str());
    ASSERT_EQ(d.size(), 2u);  // every second vertex
    EXPECT_NEAR(std::stod(d[0][5]), 30, 1e-3);
    o.ellipseScale = 0;
    std::ostringstream bad;
    EXPECT_THROW(writeMetricSvg(bad, squareMetric(Tensor2::identity()), o), InputError);
}
