#include "riemesh/fastmarch/hopf_lax.hpp"

#include "riemesh/core/tensor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace riemesh;
using riemesh::core::Point2;

namespace {
struct Tri {
    double guu, guv, gvv;
};
Tri gram(const core::Tensor2& m, const Point2& u, const Point2& v) { return {m.quad(u), m.dot(u, v), m.quad(v)}; }
}  // namespace

// A linear function U(z) = U0 + g.(z - x) with |g|_{M^-1} = 1 solves the eikonal equation: the
// update recovers U0 exactly whenever the characteristic -M^{-1} g comes from inside the triangle.
TEST(HopfLax, ExactForPlaneWaves) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> ang(-M_PI, M_PI);
    int valid = 0;
    for (int i = 0; i < 5000; ++i) {
        const core::Tensor2 m = core::Tensor2::fromEigen(1, 30, ang(rng));
        const Point2 u(1, 0), v(1, 1);
        const double phi = ang(rng);
        Point2 g(std::cos(phi), std::sin(phi));
        g /= std::sqrt(g.dot(m.inverse().apply(g)));  // |g|_{M^-1} = 1
        const double u0 = 5;
        const double a = u0 + g.dot(u), b = u0 + g.dot(v);
        const Tri t = gram(m, u, v);
        const fastmarch::TriangleUpdate r = fastmarch::solveTriangle(t.guu, t.guv, t.gvv, a, b);
        // characteristic direction arriving at x: w = -M^{-1} g = alpha u + beta v with alpha, beta >= 0
        const Point2 w = -m.inverse().apply(g);
        const double det = u.x() * v.y() - u.y() * v.x();
        const double alpha = (w.x() * v.y() - w.y() * v.x()) / det, beta = (u.x() * w.y() - u.y() * w.x()) / det;
        if (alpha > 1e-9 && beta > 1e-9) {
            ASSERT_TRUE(r.valid);
            EXPECT_NEAR(r.value, u0, 1e-9);
            EXPECT_NEAR(r.weightU / (r.weightU + r.weightV), alpha / (alpha + beta), 1e-7);
            ++valid;
        } else if (alpha < -1e-9 || beta < -1e-9) {
            EXPECT_FALSE(r.valid && std::abs(r.value - u0) < 1e-9) << "optimum outside the segment is not interior";
        }
    }
    EXPECT_GT(valid, 200);
}

// The interior value is never above the one-sided ones, and on an acute triangle it is at least
// max(a, b) (causality).
TEST(HopfLax, BoundedByOneSidedAndCausalOnAcuteTriangles) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> val(0, 2), ang(-M_PI, M_PI);
    for (int i = 0; i < 5000; ++i) {
        const core::Tensor2 m = core::Tensor2::fromEigen(1, 4, ang(rng));
        const Point2 u(1, 0), v(0, 1);
        const Tri t = gram(m, u, v);
        const double a = val(rng), b = val(rng);
        const fastmarch::TriangleUpdate r = fastmarch::solveTriangle(t.guu, t.guv, t.gvv, a, b);
        if (!r.valid) continue;
        EXPECT_LE(r.value, std::min(a + std::sqrt(t.guu), b + std::sqrt(t.gvv)) + 1e-12);
        if (t.guv >= 0) {
            EXPECT_GE(r.value, std::max(a, b) - 1e-12);
        }
    }
}

TEST(HopfLax, InfeasibleDifferenceGivesNoInteriorUpdate) {
    // |b - a| larger than |u - v|_M: the segment cannot be crossed by a unit-speed front
    EXPECT_FALSE(fastmarch::solveTriangle(1, 0, 1, 0, 10).valid);
    EXPECT_FALSE(fastmarch::solveTriangle(1, 0, 1, 0, std::numeric_limits<double>::infinity()).valid);
}
