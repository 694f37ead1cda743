#include "riemesh/core/domain.hpp"
#include "riemesh/core/error.hpp"
#include "riemesh/core/svg.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <sstream>

using namespace riemesh::core;

namespace {

TriMesh twoTriangles() {
    TriMesh m;
    m.vertices = {{0, 0}, {2, 0}, {2, 1}, {0, 1}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
}

std::size_t count(const std::string& s, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
    return n;
}

}  // namespace

TEST(Svg, FittedViewBoxAndOrientation) {
    SvgOptions o;
    o.widthPx = 210;
    o.marginPx = 5;
    std::ostringstream s;
    writeSvg(s, twoTriangles(), o);
    const std::string svg = s.str();
    // 2 x 1 physical units into 200 px: scale 100, height 100 + 2 * 5.
    EXPECT_NE(svg.find("viewBox=\"0 0 210.000 110.000\""), std::string::npos) << svg;
    EXPECT_EQ(count(svg, "<polygon "), 2u);
    // y up: physical (0, 0) is the bottom-left corner (5, 105).
    EXPECT_NE(svg.find("points=\"5.000,105.000 205.000,105.000 205.000,5.000\""), std::string::npos) << svg;
    o.yUp = false;
    std::ostringstream t;
    writeSvg(t, twoTriangles(), o);
    EXPECT_NE(t.str().find("points=\"5.000,5.000 205.000,5.000 205.000,105.000\""), std::string::npos) << t.str();
}

TEST(Svg, PerTriangleFillAndChecks) {
    SvgOptions o;
    o.triangleFill = {"#ff0000", "rgb(0,128,255)"};
    o.stroke = "none";
    std::ostringstream s;
    writeSvg(s, twoTriangles(), o);
    EXPECT_NE(s.str().find("fill=\"#ff0000\""), std::string::npos);
    EXPECT_NE(s.str().find("fill=\"rgb(0,128,255)\""), std::string::npos);
    o.triangleFill = {"#ff0000"};
    std::ostringstream bad;
    EXPECT_THROW(writeSvg(bad, twoTriangles(), o), InputError);
    o.triangleFill = {"red\"/><script>", "red"};
    EXPECT_THROW(writeSvg(bad, twoTriangles(), o), InputError);
}

TEST(Svg, DomainDrawingShadesHoles) {
    const Domain d = readPoly(std::string(RIEMESH_SOURCE_DIR) + "/samples/key.poly");
    SvgOptions o;
    std::ostringstream s;
    writeDomainSvg(s, d, o);
    const std::string svg = s.str();
    EXPECT_NE(svg.find("fill-rule=\"evenodd\""), std::string::npos);
    EXPECT_NE(svg.find("<g fill=\"" + o.holeFill + "\""), std::string::npos);
    // one even-odd fill, two hole shades, three boundary loops, two hole crosses
    EXPECT_EQ(count(svg, "<path "), 1u + 2u + 3u + 2u);
    EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
}
