// FastMarcher behaviour: step-wise runs, stop criteria, local updates, masks, bad input.
#include "riemesh/fastmarch/fast_marching.hpp"

#include "riemesh/core/error.hpp"

#include "test_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

using namespace riemesh;
using namespace riemesh::fastmarch;
using fmtest::squareGrid;

namespace {

std::vector<core::Point2> randomPoints(int n, unsigned seed, double half = 0.95) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-half, half);
    std::vector<core::Point2> p;
    for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng));
    return p;
}

void expectSameResult(const core::Grid2<double>& a, const core::Grid2<double>& b, double relTol) {
    ASSERT_EQ(a.size(), b.size());
    std::size_t bad = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (std::isinf(a[i]) || std::isinf(b[i])) {
            bad += a[i] != b[i];
            continue;
        }
        bad += std::abs(a[i] - b[i]) > relTol * std::max(1.0, std::abs(b[i]));
    }
    EXPECT_EQ(bad, 0u);
}

std::string messageOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const core::InputError& e) {
        return e.what();
    }
    return "no InputError";
}

}  // namespace

TEST(FastMarcher, StepwiseAndOneShotAgree) {
    const core::GridGeometry g = squareGrid(81);
    const core::MetricField field = fmtest::sineShear().field(g);
    const std::vector<Source> sources = {Source{{-0.3, 0.2}}, Source{{0.5, -0.4}, 7, 0.1}};
    for (HeapKind heap : {HeapKind::Lazy, HeapKind::Mutable, HeapKind::Radix}) {
        FastMarchOptions opt;
        opt.heap = heap;
        const FastMarchResult once = fastMarch(field, sources, opt);
        FastMarcher fm(field, opt);
        for (const Source& s : sources) fm.addSource(s);
        std::size_t steps = 0;
        while (fm.step()) ++steps;
        EXPECT_TRUE(fm.done());
        EXPECT_EQ(fm.stopReason(), StopReason::Exhausted);
        EXPECT_EQ(steps, g.size());
        EXPECT_EQ(fm.distance().data(), once.distance.data());
        EXPECT_EQ(fm.labels().data(), once.labels.data());
        EXPECT_EQ(fm.sources()[1].label, 7);
        EXPECT_EQ(fm.sources()[0].label, 0);
    }
    // the three queues compute the same thing
    FastMarchOptions lazy, mut, radix;
    mut.heap = HeapKind::Mutable;
    radix.heap = HeapKind::Radix;
    EXPECT_EQ(fastMarch(field, sources, lazy).distance.data(), fastMarch(field, sources, mut).distance.data());
    const FastMarchResult r = fastMarch(field, sources, radix);
    EXPECT_EQ(fastMarch(field, sources, lazy).distance.data(), r.distance.data());
    EXPECT_EQ(fastMarch(field, sources, lazy).labels.data(), r.labels.data());
}

// The radix heap is monotone: a source seeded below the last accepted value (into a
// propagation stopped by the distance bound) re-bases it, and the result equals one march
// from both sources.
TEST(FastMarcher, RadixHeapTakesASourceBelowTheFront) {
    const core::GridGeometry g = squareGrid(81);
    const core::MetricField field = fmtest::swirl().field(g);
    const std::vector<Source> both = {Source{{-0.5, -0.5}}, Source{{0.6, 0.5}}};
    FastMarchOptions opt;
    opt.heap = HeapKind::Radix;
    const FastMarchResult full = fastMarch(field, both, opt);
    opt.maxDistance = 0.4;
    FastMarcher fm(field, opt);
    fm.addSource(both[0]);
    EXPECT_EQ(fm.run(), StopReason::DistanceBound);
    fm.addSource(both[1]);
    fm.run();
    std::size_t reached = 0;
    for (std::size_t i = 0; i < g.size(); ++i) {
        if (!(full.distance[i] <= 0.4)) continue;
        ++reached;
        EXPECT_EQ(fm.distance()[i], full.distance[i]) << "node " << i;
    }
    EXPECT_GT(reached, 100u);
}

// Moving a few of many sources: reopening their cells and the cells next to them and marching
// again from the settled values around them gives the labels and distances of a full march
// from the moved set (to 1e-12 relative), touching a fraction of the grid; restore() brings
// the earlier state back exactly.
TEST(FastMarcher, ReopenRemarchesMovedCellsLikeAFullMarch) {
    const core::GridGeometry g = squareGrid(121);
    const core::MetricField field = fmtest::sineShear().field(g);
    std::vector<Source> sources;
    for (const core::Point2& p : randomPoints(60, 5, 0.9)) sources.push_back(Source{p});
    for (HeapKind heap : {HeapKind::Lazy, HeapKind::Radix}) {
        FastMarchOptions opt;
        opt.heap = heap;
        FastMarcher fm(field, opt);
        for (const Source& s : sources) fm.addSource(s);
        fm.run();
        const FastMarchResult before = fm.result();
        std::vector<Source> moved = sources;
        std::vector<char> redo(sources.size(), 0);
        for (int i : {3, 17, 40}) {
            moved[std::size_t(i)].position += core::Point2(0.03, -0.02);
            redo[std::size_t(i)] = 1;
        }
        const std::vector<char> changed = redo;
        for (int r = 0; r < g.height; ++r)  // the neighbours of the moved cells (8-connected)
            for (int c = 0; c + 1 < g.width; ++c)
                for (int dr : {0, 1})
                    for (int dc : {-1, 0, 1}) {
                        if ((dr == 0 && dc <= 0) || r + dr >= g.height || c + dc < 0) continue;
                        const int a = before.labels(r, c), b = before.labels(r + dr, c + dc);
                        if (changed[std::size_t(a)]) redo[std::size_t(b)] = 1;
                        if (changed[std::size_t(b)]) redo[std::size_t(a)] = 1;
                    }
        std::vector<std::uint32_t> nodes;
        for (std::size_t k = 0; k < g.size(); ++k)
            if (redo[std::size_t(before.labels[k])]) nodes.push_back(std::uint32_t(k));
        EXPECT_LT(nodes.size(), g.size() / 2);
        EXPECT_GT(fm.reopen(nodes), 0u);
        for (std::size_t i = 0; i < sources.size(); ++i)
            if (redo[i]) fm.addSource(Source{moved[i].position, int(i)});
        fm.run();
        const FastMarchResult full = fastMarch(field, moved, opt);
        expectSameResult(fm.distance(), full.distance, 1e-12);
        EXPECT_EQ(fm.labels().data(), full.labels.data());
        EXPECT_LE(fm.acceptedInPropagation(), 2 * nodes.size());
        fm.restore(before);
        EXPECT_EQ(fm.distance().data(), before.distance.data());
        EXPECT_EQ(fm.labels().data(), before.labels.data());
        EXPECT_TRUE(fm.done());
        // A window cutting through cells, sources unchanged: the front from the values around
        // it (and the sources seeding nodes inside it) rebuilds the same field.
        nodes.clear();
        for (int r = 30; r < 70; ++r)
            for (int c = 40; c < 90; ++c) nodes.push_back(std::uint32_t(g.index(r, c)));
        fm.reopen(nodes);
        for (std::size_t i = 0; i < sources.size(); ++i) {
            const core::Point2 q = g.toGrid(sources[i].position);
            if (q.y() >= 24 && q.y() <= 76 && q.x() >= 34 && q.x() <= 96)
                fm.addSource(Source{sources[i].position, int(i)});
        }
        fm.run();
        expectSameResult(fm.distance(), before.distance, 1e-12);
        EXPECT_EQ(fm.labels().data(), before.labels.data());
    }
}

TEST(FastMarcher, ReopenNeedsAFinishedPropagation) {
    const core::GridGeometry g = squareGrid(41);
    const core::MetricField field = core::MetricField::constant(g, fmtest::rotatedMetric(3));
    FastMarchOptions opt;
    opt.maxDistance = 0.3;
    FastMarcher fm(field, opt);
    fm.addSource(Source{{0, 0}});
    fm.run();
    EXPECT_THROW(fm.reopen({0, 1}), std::logic_error);
    FastMarcher other(field);
    other.addSource(Source{{0, 0}});
    other.run();
    EXPECT_THROW(other.reopen({std::uint32_t(g.size())}), core::InputError);
    const FastMarchResult small = fastMarch(core::MetricField::constant(squareGrid(11), fmtest::rotatedMetric(3)), {});
    EXPECT_THROW(other.restore(small), core::InputError);
}

TEST(FastMarcher, StopCriteria) {
    const core::GridGeometry g = squareGrid(101);
    const core::MetricField field = core::MetricField::constant(g, fmtest::rotatedMetric(10));
    const FastMarchResult full = fastMarch(field, {Source{{0, 0}}});
    {
        FastMarchOptions opt;
        opt.maxDistance = 0.5;
        const FastMarchResult r = fastMarch(field, {Source{{0, 0}}}, opt);
        EXPECT_EQ(r.stop, StopReason::DistanceBound);
        std::size_t below = 0;
        for (std::size_t i = 0; i < g.size(); ++i) {
            if (full.distance[i] <= 0.5) {
                ++below;
                EXPECT_EQ(r.distance[i], full.distance[i]);
            }
        }
        EXPECT_EQ(r.accepted, below);
    }
    {
        FastMarchOptions opt;
        opt.maxAccepted = 1234;
        FastMarcher fm(field, opt);
        fm.addSource(Source{{0, 0}});
        EXPECT_EQ(fm.run(), StopReason::NodeCount);
        EXPECT_EQ(fm.acceptedInPropagation(), 1234u);
    }
    {
        FastMarchOptions opt;
        const core::Point2 target(0.31, -0.27);
        opt.targets = {target};
        const FastMarchResult r = fastMarch(field, {Source{{0, 0}}}, opt);
        EXPECT_EQ(r.stop, StopReason::TargetsReached);
        EXPECT_LT(r.accepted, g.size());
        const core::Point2 q = g.toGrid(target);
        for (int dr = 0; dr < 2; ++dr)
            for (int dc = 0; dc < 2; ++dc) {
                const std::size_t i = g.index(int(q.y()) + dr, int(q.x()) + dc);
                EXPECT_EQ(r.distance[i], full.distance[i]);
            }
    }
}

// Local updates equal a full recomputation with all sources, and each insertion touches about
// as many nodes as its new Voronoi cell holds, not the whole grid.
TEST(FastMarcher, LocalUpdateEqualsFullRecomputationAndTracksCellSize) {
    const core::GridGeometry g = squareGrid(201);
    for (const core::MetricField& field :
         {core::MetricField::constant(g, fmtest::rotatedMetric(10)), fmtest::cubicStretch().field(g)}) {
        const auto pts = randomPoints(40, 5);
        FastMarcher fm(field);
        std::vector<Source> all;
        double ratioSum = 0;
        std::size_t touchedLate = 0;
        for (std::size_t i = 0; i < pts.size(); ++i) {
            all.push_back(Source{pts[i]});
            const std::size_t touched = fm.insert(all.back());
            std::size_t cell = 0;
            for (std::int32_t l : fm.labels().data()) cell += l == int(i);
            EXPECT_GE(touched, cell);
            if (i == 0) {
                EXPECT_EQ(touched, g.size());
            }
            if (i >= 1 && cell > 0) ratioSum += double(touched) / double(cell);
            if (i >= 20) touchedLate += touched;
            if (i >= 1) {
                EXPECT_LE(touched, 2 * cell + 400) << "insertion " << i;  // cell plus a band
            }
        }
        std::printf(
            "[local update] mean touched / new cell size %.2f; insertions 20..39 touched %zu nodes "
            "(grid %zu)\n",
            ratioSum / double(pts.size() - 1), touchedLate, g.size());
        EXPECT_LT(touchedLate, g.size());  // 20 insertions touch less than one grid's worth
        const FastMarchResult full = fastMarch(field, all);
        expectSameResult(fm.distance(), full.distance, 1e-12);
        std::size_t labelDiff = 0;
        for (std::size_t i = 0; i < g.size(); ++i) labelDiff += fm.labels()[i] != full.labels[i];
        EXPECT_LE(labelDiff, 5u) << "labels may differ only at exact ties";
    }
}

// More than 252 insertions exercise the epoch wrap-around.
TEST(FastMarcher, ManyInsertionsStayConsistent) {
    const core::GridGeometry g = squareGrid(61);
    const core::MetricField field = core::MetricField::euclidean(g);
    const auto pts = randomPoints(300, 9, 1.0);
    FastMarcher fm(field);
    std::vector<Source> all;
    for (const auto& p : pts) {
        all.push_back(Source{p});
        fm.insert(all.back());
    }
    expectSameResult(fm.distance(), fastMarch(field, all).distance, 1e-12);
}

// Walled-off nodes are unreachable: +infinity and label -1, even with long adaptive offsets.
TEST(FastMarcher, MaskWallsOffUnreachableNodes) {
    const core::GridGeometry g = squareGrid(101);
    core::Grid2<std::uint8_t> mask(g, 1);
    for (std::size_t i = 0; i < g.size(); ++i) {
        const double r = g.position(i).norm();
        if (r > 0.5 && r < 0.53) mask[i] = 0;  // a thin ring
    }
    for (double mu : {1.0, 10.0, 50.0}) {
        const core::MetricField field = core::MetricField::constant(g, fmtest::rotatedMetric(mu));
        const FastMarchResult r = fastMarch(field, {Source{{0.8, -0.7}}}, {}, &mask);
        std::size_t leaked = 0, reached = 0;
        for (std::size_t i = 0; i < g.size(); ++i) {
            const bool insideRing = g.position(i).norm() <= 0.5;
            if (insideRing || !mask[i]) {
                leaked += std::isfinite(r.distance[i]) || r.labels[i] != -1;
            } else {
                reached += std::isfinite(r.distance[i]) && r.labels[i] == 0;
            }
        }
        EXPECT_EQ(leaked, 0u) << "mu " << mu;
        std::size_t outside = 0;
        for (std::size_t i = 0; i < g.size(); ++i) outside += mask[i] && g.position(i).norm() > 0.5;
        EXPECT_EQ(reached, outside) << "mu " << mu;
    }
}

TEST(FastMarcher, BadInputNamesTheNodeOrPoint) {
    const core::GridGeometry g = squareGrid(21);
    core::MetricField field = core::MetricField::euclidean(g);
    field.tensors()(3, 4) = core::Tensor2(1, 2, 1);
    EXPECT_NE(messageOf([&] { FastMarcher fm(field); }).find("row 3, col 4"), std::string::npos);
    field.tensors()(3, 4) = core::Tensor2(1, std::nan(""), 1);
    EXPECT_NE(messageOf([&] { FastMarcher fm(field); }).find("not finite"), std::string::npos);

    const core::MetricField ok = core::MetricField::euclidean(g);
    FastMarcher fm(ok);
    const std::string outside = messageOf([&] { fm.addSource(Source{{1.5, 0.25}}); });
    EXPECT_NE(outside.find("(1.5, 0.25)"), std::string::npos) << outside;
    EXPECT_NE(outside.find("outside the grid"), std::string::npos) << outside;

    core::Grid2<std::uint8_t> mask(g, 1);
    mask(10, 10) = 0;
    FastMarcher masked(ok, {}, &mask);
    const std::string hole = messageOf([&] { masked.addSource(Source{{0.01, 0.0}}); });
    EXPECT_NE(hole.find("outside the domain mask"), std::string::npos) << hole;
    EXPECT_NE(hole.find("(0.01, 0)"), std::string::npos) << hole;

    const core::Grid2<std::uint8_t> small(squareGrid(20), 1);
    const std::string size = messageOf([&] { FastMarcher m(ok, {}, &small); });
    EXPECT_NE(size.find("20 x 20"), std::string::npos) << size;
    EXPECT_NE(size.find("21 x 21"), std::string::npos) << size;
}

TEST(FastMarcher, OffNodeSourceGetsExactLocalDistanceOnlyNearby) {
    const core::GridGeometry g = squareGrid(41);
    const core::Tensor2 m = fmtest::rotatedMetric(3);
    const core::MetricField field = core::MetricField::constant(g, m);
    const core::Point2 s(0.123, -0.077);
    FastMarchOptions opt;
    opt.exactStencilNeighbours = false;
    FastMarcher fm(field, opt);
    fm.addSource(Source{s, 4, 0.5});
    // before any step only the four cell corners hold values
    std::size_t seeded = 0;
    for (std::size_t i = 0; i < g.size(); ++i)
        if (std::isfinite(fm.distance()[i])) {
            ++seeded;
            EXPECT_NEAR(fm.distance()[i], 0.5 + m.norm(g.position(i) - s), 1e-12);
            EXPECT_EQ(fm.labels()[i], 4);
        }
    EXPECT_EQ(seeded, 4u);
    EXPECT_EQ(fm.run(), StopReason::Exhausted);
    for (std::size_t i = 0; i < g.size(); ++i) EXPECT_GE(fm.distance()[i], 0.5);
}
