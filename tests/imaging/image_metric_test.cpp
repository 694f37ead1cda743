#include "riemesh/imaging/image_metric.hpp"
#include "riemesh/core/error.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace riemesh;

namespace {

/// A vertical step edge between x = 31 and x = 32 (optionally tilted by `slope` px per row).
imaging::ImageValues edge(int channels, double slope = 0) {
    imaging::ImageValues v;
    v.width = 64, v.height = 64, v.channels = channels;
    v.data.resize(64 * 64 * std::size_t(channels));
    for (int r = 0; r < 64; ++r)
        for (int c = 0; c < 64; ++c)
            for (int k = 0; k < channels; ++k)
                v.at(r, c, k) = c + 0.5 > 32 + slope * (r - 32) ? 200.f : 50.f - 10.f * k;
    return v;
}

imaging::ImageMetricOptions withKind(imaging::ImageMetricKind k) {
    imaging::ImageMetricOptions o;
    o.kind = k;
    o.budget.vertices = 300;
    return o;
}

}  // namespace

TEST(ImageMetric, EdgeMetricsAreCheapAlongTheEdge) {
    for (auto kind : {imaging::ImageMetricKind::Hessian, imaging::ImageMetricKind::Structure}) {
        for (int ch : {1, 3}) {
            const auto r = imaging::imageMetric(edge(ch), withKind(kind));
            for (int col : {30, 31, 32, 33}) {
                const core::TensorEigen e = r.metric.node(32, col).eigen();
                EXPECT_GT(std::abs(e.e1.y()), 0.99) << imaging::toString(kind) << " col " << col;
                EXPECT_GT(std::sqrt(e.l2 / e.l1), 2.0) << imaging::toString(kind) << " col " << col;
            }
            // Far from the edge the metric is (nearly) isotropic and coarser.
            const core::TensorEigen far = r.metric.node(32, 5).eigen();
            EXPECT_LT(std::sqrt(far.l2 / far.l1), 1.5);
            EXPECT_LT(far.l2, r.metric.node(32, 31).eigen().l2);
        }
    }
}

TEST(ImageMetric, TiltedEdgeOrientation) {
    const double slope = 0.5;  // edge direction (slope, 1) normalised
    const auto r = imaging::imageMetric(edge(1, slope), withKind(imaging::ImageMetricKind::Hessian));
    const core::TensorEigen e = r.metric.node(32, 31).eigen();
    const core::Point2 dir = core::Point2(slope, 1).normalized();
    EXPECT_GT(std::abs(e.e1.dot(dir)), 0.97);
}

TEST(ImageMetric, IsotropicKindsAndDensity) {
    for (auto kind : {imaging::ImageMetricKind::Gradient, imaging::ImageMetricKind::Curvature,
                      imaging::ImageMetricKind::Euclidean}) {
        const auto r = imaging::imageMetric(edge(1), withKind(kind));
        const core::Tensor2& t = r.metric.node(32, 31);
        EXPECT_NEAR(t.m12, 0.0, 1e-12);
        EXPECT_NEAR(t.m11, t.m22, 1e-9 * t.m11);
        if (kind != imaging::ImageMetricKind::Euclidean) {
            EXPECT_GT(t.m11, 2 * r.metric.node(32, 5).m11);
        }
    }
    auto o = withKind(imaging::ImageMetricKind::Curvature);
    o.curvature.firstFundamentalForm = true;
    const auto s = imaging::imageMetric(edge(1), o);
    EXPECT_GT(std::sqrt(s.metric.node(32, 31).eigen().l2 / s.metric.node(32, 31).eigen().l1), 1.5);
}

TEST(ImageMetric, BudgetScalingHonoursBoundsAndCount) {
    auto o = withKind(imaging::ImageMetricKind::Hessian);
    o.budget.minSizePx = 1.5;
    o.budget.maxSizePx = 20;
    o.budget.maxAnisotropy = 5;
    for (double n : {100.0, 400.0}) {
        o.budget.vertices = n;
        const auto r = imaging::imageMetric(edge(1), o);
        EXPECT_NEAR(r.predictedVertices, n, 1e-3 * n);
        double integral = 0;
        for (std::size_t i = 0; i < r.metric.tensors().size(); ++i) {
            const core::TensorEigen e = r.metric.node(i).eigen();
            EXPECT_LE(e.l2, 1 / (1.5 * 1.5) * (1 + 1e-9));
            EXPECT_GE(e.l1, 1 / (20.0 * 20.0) * (1 - 1e-9));
            EXPECT_LE(std::sqrt(e.l2 / e.l1), 5 * (1 + 1e-6));
            integral += std::sqrt(r.metric.node(i).det());
        }
        EXPECT_NEAR(o.budget.unitMeshConstant * integral, n, 1e-3 * n);
    }
}

TEST(ImageMetric, BadOptionsThrow) {
    auto o = withKind(imaging::ImageMetricKind::Structure);
    o.structure.alpha = 1.5;
    EXPECT_THROW(imaging::imageMetric(edge(1), o), core::InputError);
    o = withKind(imaging::ImageMetricKind::Hessian);
    o.hessian.floor = 0;
    EXPECT_THROW(imaging::imageMetric(edge(1), o), core::InputError);
    o = withKind(imaging::ImageMetricKind::Gradient);
    o.budget.minSizePx = -1;
    EXPECT_THROW(imaging::imageMetric(edge(1), o), core::InputError);
}

TEST(ImageMetric, KindNamesRoundTripAndRejectUnknownNames) {
    using K = imaging::ImageMetricKind;
    for (K k : {K::Euclidean, K::Gradient, K::Structure, K::Hessian, K::Curvature})
        EXPECT_EQ(imaging::parseImageMetricKind(imaging::toString(k)), k);
    try {
        imaging::parseImageMetricKind("hesian");
        FAIL() << "no error for an unknown kind";
    } catch (const core::InputError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "metric kind 'hesian' is unknown: expected euclidean, gradient, structure, hessian or curvature");
    }
    EXPECT_EQ(imaging::ImageMetricOptions{}.kind, K::Structure);  // the default of riemesh image and metric
}

namespace {

/// A smooth colour pattern with a tilted edge: every kind has detail everywhere.
imaging::ImageValues pattern(int w, int h, int channels) {
    imaging::ImageValues v;
    v.width = w, v.height = h, v.channels = channels;
    v.data.resize(std::size_t(w) * std::size_t(h) * std::size_t(channels));
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c)
            for (int k = 0; k < channels; ++k)
                v.at(r, c, k) =
                    float(120 + 60 * std::sin(0.13 * c + 0.5 * k) * std::cos(0.09 * r) + (c > 0.4 * r + 10 ? 50 : 0));
    return v;
}

}  // namespace

// The metric on every s-th pixel holds the full-resolution tensors at those pixels, bit for bit
// (without budget scaling, which counts the nodes' areas and so differs), for every kind.
TEST(ImageMetric, NodeSpacingKeepsTheTensorsAtTheNodes) {
    using K = imaging::ImageMetricKind;
    for (K kind : {K::Gradient, K::Structure, K::Hessian, K::Curvature}) {
        for (int ch : {1, 3}) {
            const auto img = pattern(53, 38, ch);
            imaging::ImageMetricOptions o;
            o.kind = kind;
            o.threads = 1;
            const auto full = imaging::imageMetric(img, o);
            for (int s : {2, 3, 4}) {
                o.nodeSpacingPx = s;
                const auto coarse = imaging::imageMetric(img, o);
                const core::GridGeometry& g = coarse.metric.geometry();
                ASSERT_EQ(g.width, 52 / s + 1);
                ASSERT_EQ(g.height, 37 / s + 1);
                EXPECT_EQ(g.spacing, double(s));
                for (int r = 0; r < g.height; ++r)
                    for (int c = 0; c < g.width; ++c) {
                        const core::Tensor2 &a = coarse.metric.node(r, c), &b = full.metric.node(r * s, c * s);
                        ASSERT_EQ(a.m11, b.m11) << imaging::toString(kind) << " s " << s << " node " << r << "," << c;
                        ASSERT_EQ(a.m12, b.m12);
                        ASSERT_EQ(a.m22, b.m22);
                    }
            }
        }
    }
}

// With a budget, each node counts for the pixels it stands for: the coarse metric meets the
// budget and its scale stays close to the full-resolution one.
TEST(ImageMetric, NodeSpacingBudgetCountsNodeAreas) {
    const auto img = pattern(97, 61, 1);
    imaging::ImageMetricOptions o;
    o.budget.vertices = 400;
    const auto full = imaging::imageMetric(img, o);
    o.nodeSpacingPx = 4;
    const auto coarse = imaging::imageMetric(img, o);
    EXPECT_NEAR(coarse.predictedVertices, 400, 0.4);
    EXPECT_NEAR(coarse.scale, full.scale, 0.05 * full.scale);
    EXPECT_NEAR(coarse.meanAnisotropy, full.meanAnisotropy, 0.05 * full.meanAnisotropy);
    o.nodeSpacingPx = 0;
    EXPECT_THROW(imaging::imageMetric(img, o), core::InputError);
}

// Threads change nothing: the same tensors, scale and prediction bit for bit, for every kind.
TEST(ImageMetric, SameResultForOneAndTwoThreads) {
    using K = imaging::ImageMetricKind;
    const auto img = pattern(70, 45, 3);
    for (K kind : {K::Gradient, K::Structure, K::Hessian, K::Curvature}) {
        for (int s : {1, 3}) {
            imaging::ImageMetricOptions o;
            o.kind = kind;
            o.nodeSpacingPx = s;
            o.budget.vertices = 200;
            o.threads = 1;
            const auto one = imaging::imageMetric(img, o);
            o.threads = 2;
            const auto two = imaging::imageMetric(img, o);
            EXPECT_EQ(one.scale, two.scale) << imaging::toString(kind);
            EXPECT_EQ(one.predictedVertices, two.predictedVertices);
            ASSERT_EQ(one.metric.tensors().size(), two.metric.tensors().size());
            for (std::size_t i = 0; i < one.metric.tensors().size(); ++i) {
                ASSERT_EQ(one.metric.node(i).m11, two.metric.node(i).m11) << imaging::toString(kind) << " node " << i;
                ASSERT_EQ(one.metric.node(i).m12, two.metric.node(i).m12);
                ASSERT_EQ(one.metric.node(i).m22, two.metric.node(i).m22);
            }
        }
    }
}
