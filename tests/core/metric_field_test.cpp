#include "riemesh/core/metric_field.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace riemesh::core;

namespace {
GridGeometry geom(int w, int h, Point2 o = {0, 0}, double s = 1) {
    GridGeometry g;
    g.width = w;
    g.height = h;
    g.origin = o;
    g.spacing = s;
    return g;
}
}  // namespace

TEST(GridGeometry, IndexPositionRoundTrip) {
    const GridGeometry g = geom(7, 5, {-1.5, 2.0}, 0.25);
    for (int r = 0; r < g.height; ++r)
        for (int c = 0; c < g.width; ++c) {
            const std::size_t i = g.index(r, c);
            EXPECT_EQ(g.rowOf(i), r);
            EXPECT_EQ(g.colOf(i), c);
            const Point2 p = g.position(r, c);
            EXPECT_NEAR(p.x(), -1.5 + 0.25 * c, 1e-15);
            EXPECT_NEAR(p.y(), 2.0 + 0.25 * r, 1e-15);
            EXPECT_NEAR((g.toGrid(p) - Point2(c, r)).norm(), 0.0, 1e-12);
        }
    EXPECT_TRUE(g.contains(g.maxCorner()));
    EXPECT_FALSE(g.contains(g.maxCorner() + Point2(0.01, 0)));
}

TEST(MetricField, BilinearInterpolationIsExactOnAffineFields) {
    const GridGeometry g = geom(4, 3, {1, 1}, 0.5);
    Grid2<Tensor2> t(g);
    auto field = [](const Point2& p) { return Tensor2(2 + p.x(), 0.1 * p.y(), 3 + p.x() + p.y()); };
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = field(g.position(i));
    const MetricField m(std::move(t));
    for (const Point2& p : {Point2(1.2, 1.3), Point2(2.4, 1.9), Point2(1, 1), Point2(2.5, 2)}) {
        const Tensor2 a = m.at(p), b = field(p);
        EXPECT_NEAR(a.m11, b.m11, 1e-12);
        EXPECT_NEAR(a.m12, b.m12, 1e-12);
        EXPECT_NEAR(a.m22, b.m22, 1e-12);
    }
    // Outside: clamped to the border.
    EXPECT_NEAR(m.at({10, 1}).m11, field({2.5, 1}).m11, 1e-12);
}

TEST(MetricField, EdgeLengthConstantMetric) {
    const Tensor2 t = Tensor2::fromEigen(1, 100, 0.3);
    const MetricField m = MetricField::constant(geom(3, 3), t);
    const Point2 p(0.2, 0.4), q(1.7, 1.1);
    EXPECT_NEAR(m.edgeLength(p, q), std::sqrt((q - p).dot(t.matrix() * (q - p))), 1e-12);
}

TEST(MetricField, IsotropicCostAndSpeed) {
    const GridGeometry g = geom(2, 2);
    Grid2<double> s(g, 4.0);
    EXPECT_NEAR(MetricField::isotropic(s, ScalarKind::Cost).node(0).m11, 16.0, 1e-12);
    EXPECT_NEAR(MetricField::isotropic(s, ScalarKind::Speed).node(0).m11, 1.0 / 16.0, 1e-12);
    s(1, 0) = 0.0;
    try {
        MetricField::isotropic(s, ScalarKind::Speed, "w.npy");
        FAIL() << "expected an error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("w.npy: node (row 1, col 0)"), std::string::npos) << e.what();
    }
}

TEST(MetricField, ValidateNamesFirstBadNode) {
    const GridGeometry g = geom(5, 4);
    Grid2<Tensor2> t(g, Tensor2::identity());
    t(2, 3) = Tensor2(1, 3, 1);
    t(3, 1) = Tensor2(NAN, 0, 1);
    const MetricField m(std::move(t));
    try {
        m.validate("m.npy");
        FAIL() << "expected an error";
    } catch (const InputError& e) {
        const std::string w = e.what();
        EXPECT_NE(w.find("m.npy: node (row 2, col 3)"), std::string::npos) << w;
        EXPECT_NE(w.find("not positive definite"), std::string::npos) << w;
    }
    EXPECT_THROW(MetricField::constant(g, Tensor2(1, 1, 1)), InputError);
    GridGeometry bad = g;
    bad.spacing = 0;
    EXPECT_THROW(MetricField::euclidean(bad), InputError);
}

TEST(MetricField, MaxAnisotropy) {
    const GridGeometry g = geom(3, 3);
    Grid2<Tensor2> t(g, Tensor2::identity());
    t(1, 1) = Tensor2::fromEigen(1, 49, 0.3);
    EXPECT_NEAR(MetricField(std::move(t)).maxAnisotropy(), 7.0, 1e-9);
}
