// Tests of geodesic_lloyd.hpp: energy never increases, constraints hold, step-wise = one-shot.

#include "riemesh/refine/geodesic_lloyd.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/refine/delaunay_refinement.hpp"

#include "domain_fixtures.hpp"

#include <gtest/gtest.h>

using namespace riemesh;
using namespace dtest;

namespace {

struct LloydCase {
    Domain dom;
    refine::DomainCanvas cv;
    std::vector<refine::MeshPoint> points;
};

LloydCase refined(const char* name, const MetricField* metric, double size) {
    LloydCase s{load(name), {}, {}};
    refine::CanvasOptions co;
    co.targetEdge = size;
    s.cv = refine::makeDomainCanvas(s.dom, metric, co);
    refine::RefinementOptions o;
    o.maxCircumradius = size / std::sqrt(3.0);
    s.points = refine::refineDomain(s.dom, s.cv, o).points;
    return s;
}

}  // namespace

TEST(GeodesicLloyd, EnergyNeverIncreasesAndConstraintsHold) {
    const LloydCase s = refined("key.poly", nullptr, 0.8);
    refine::LloydOptions o;
    o.maxIterations = 6;
    o.relativeTolerance = 0;
    const auto r = refine::geodesicLloyd(s.dom, s.cv, s.points, o);
    ASSERT_GE(r.energy.size(), 2u);
    for (std::size_t k = 1; k < r.energy.size(); ++k) EXPECT_LE(r.energy[k], r.energy[k - 1]) << "iteration " << k;
    EXPECT_LT(r.energy.back(), r.energy.front());
    ASSERT_EQ(r.points.size(), s.points.size());
    for (std::size_t i = 0; i < r.points.size(); ++i) {
        const auto& p = r.points[i];
        EXPECT_EQ(p.kind, s.points[i].kind);
        if (p.kind == refine::PointKind::Corner) {
            EXPECT_EQ(p.position, s.points[i].position);
        }
        if (p.kind == refine::PointKind::Segment) {
            const auto& sg = s.dom.segments()[p.segment];
            EXPECT_LT(segDist(p.position, s.dom.vertices()[sg.a], s.dom.vertices()[sg.b]), 1e-12);
            EXPECT_GT(p.t, 0);
            EXPECT_LT(p.t, 1);
        }
        if (p.kind == refine::PointKind::Interior) {
            EXPECT_TRUE(s.dom.contains(p.position));
        }
    }
    EXPECT_NE(r.stop, refine::LloydStop::Running);
}

TEST(GeodesicLloyd, AnisotropicEnergyNeverIncreases) {
    const MetricField metric = rotatingMetric(square(-1, 11, 120), 1.0, 0.2, 10);
    const LloydCase s = refined("square_hole.poly", &metric, 1.0);
    refine::LloydOptions o;
    o.maxIterations = 5;
    const auto r = refine::geodesicLloyd(s.dom, s.cv, s.points, o);
    for (std::size_t k = 1; k < r.energy.size(); ++k) EXPECT_LE(r.energy[k], r.energy[k - 1]);
    EXPECT_DOUBLE_EQ(r.energy.front(), refine::lloydEnergy(s.cv, s.points));
    EXPECT_DOUBLE_EQ(r.energy.back(), refine::lloydEnergy(s.cv, r.points));
}

TEST(GeodesicLloyd, StepwiseEqualsOneShot) {
    const LloydCase s = refined("letter_a.poly", nullptr, 0.6);
    refine::LloydOptions o;
    o.maxIterations = 4;
    const auto once = refine::geodesicLloyd(s.dom, s.cv, s.points, o);
    refine::GeodesicLloyd l(s.dom, s.cv, s.points, o);
    l.init();
    int steps = 0;
    while (l.step()) ++steps;
    EXPECT_EQ(steps, once.iterations);
    EXPECT_EQ(l.stopReason(), once.stop);
    ASSERT_EQ(l.energy(), once.energy);
    for (std::size_t i = 0; i < once.points.size(); ++i) EXPECT_EQ(l.points()[i].position, once.points[i].position);
}

TEST(GeodesicLloyd, ConvergesOnUniformSquare) {
    const LloydCase s = refined("square_hole.poly", nullptr, 1.0);
    refine::LloydOptions o;
    o.maxIterations = 200;
    o.relativeTolerance = 1e-3;
    const auto r = refine::geodesicLloyd(s.dom, s.cv, s.points, o);
    EXPECT_TRUE(r.stop == refine::LloydStop::Converged || r.stop == refine::LloydStop::NoDescent)
        << refine::toString(r.stop);
    EXPECT_LT(r.iterations, 200);
}

TEST(GeodesicLloyd, BadInput) {
    const LloydCase s = refined("key.poly", nullptr, 2.0);
    refine::LloydOptions o;
    o.maxIterations = -1;
    EXPECT_THROW(refine::GeodesicLloyd(s.dom, s.cv, s.points, o), core::InputError);
    EXPECT_THROW(refine::GeodesicLloyd(s.dom, s.cv, s.points, {}, std::vector<char>(3, 0)), core::InputError);
    EXPECT_THROW(refine::GeodesicLloyd(s.dom, s.cv, {}, {}), core::InputError);
}
