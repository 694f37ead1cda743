#include "riemesh/refine/farthest_point_sampling.hpp"

#include "riemesh/core/error.hpp"

#include "block_max.hpp"
#include "rectangle_sides.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace riemesh::refine {

using core::GridGeometry;
using core::InputError;
using core::Point2;

namespace detail {

void BlockMax::build(const core::Grid2<double>& values, const fastmarch::StencilField& inside, int blockNodes) {
    inside_ = &inside;
    b_ = blockNodes;
    bx_ = (values.width() + b_ - 1) / b_;
    by_ = (values.height() + b_ - 1) / b_;
    const std::size_t blocks = std::size_t(bx_) * std::size_t(by_);
    leaves_ = 1;
    while (leaves_ < blocks) leaves_ *= 2;
    tree_.assign(2 * leaves_, Entry{});
    for (std::size_t b = 0; b < blocks; ++b) tree_[leaves_ + b] = scan(values, b);
    for (std::size_t i = leaves_ - 1; i >= 1; --i)
        tree_[i] = better(tree_[2 * i + 1], tree_[2 * i]) ? tree_[2 * i + 1] : tree_[2 * i];
    rescans_ = 0;
}

BlockMax::Entry BlockMax::scan(const core::Grid2<double>& values, std::size_t block) const {
    const int br = int(block / std::size_t(bx_)), bc = int(block % std::size_t(bx_));
    const int r1 = std::min(values.height(), (br + 1) * b_), c1 = std::min(values.width(), (bc + 1) * b_);
    const GridGeometry& g = values.geometry();
    Entry best;
    for (int r = br * b_; r < r1; ++r) {
        for (int c = bc * b_; c < c1; ++c) {
            const std::size_t x = g.index(r, c);
            if (values[x] > best.value && inside_->inside(x)) best = Entry{values[x], std::uint32_t(x)};
        }
    }
    return best;
}

void BlockMax::set(std::size_t block, Entry e) {
    std::size_t i = leaves_ + block;
    tree_[i] = e;
    for (i /= 2; i >= 1; i /= 2) tree_[i] = better(tree_[2 * i + 1], tree_[2 * i]) ? tree_[2 * i + 1] : tree_[2 * i];
}

BlockMax::Entry BlockMax::top(const core::Grid2<double>& values) {
    for (;;) {
        const Entry t = tree_[1];
        if (t.value == -std::numeric_limits<double>::infinity() || values[t.node] == t.value) return t;
        const GridGeometry& g = values.geometry();
        const std::size_t block =
            std::size_t(g.rowOf(t.node) / b_) * std::size_t(bx_) + std::size_t(g.colOf(t.node) / b_);
        set(block, scan(values, block));
        ++rescans_;
    }
}

}  // namespace detail

namespace {

std::string pointText(const Point2& p) {
    std::ostringstream os;
    os << "(" << p.x() << ", " << p.y() << ")";
    return os.str();
}

void validateOptions(const FarthestPointOptions& o, std::size_t inside, const GridGeometry& g) {
    if (inside == 0)
        throw InputError("farthest point sampling: the domain mask has no node inside the " + std::to_string(g.width) +
                         " x " + std::to_string(g.height) + " grid (the domain does not overlap the grid)");
    if (o.targetEps && !(*o.targetEps > 0))
        throw InputError("farthest point sampling: target eps must be > 0 (metric length units), got " +
                         std::to_string(*o.targetEps));
    if (o.maxPoints == 0 && !o.targetEps)
        throw InputError("farthest point sampling: give a number of points or a target eps");
    if (o.maxPoints > inside)
        throw InputError("farthest point sampling: " + std::to_string(o.maxPoints) +
                         " points asked, but the grid has only " + std::to_string(inside) + " nodes inside the domain");
    if (o.maxPoints > 0 && o.initialPoints.size() > o.maxPoints)
        throw InputError("farthest point sampling: " + std::to_string(o.initialPoints.size()) +
                         " initial points exceed the " + std::to_string(o.maxPoints) + " points asked");
    if (o.blockNodes < 2) throw InputError("farthest point sampling: blockNodes must be >= 2");
    if (!(o.snapToSides >= 0 && o.snapToSides < 1))
        throw InputError("farthest point sampling: snapToSides must be in [0, 1), got " +
                         std::to_string(o.snapToSides));
    const fastmarch::FastMarchOptions& m = o.marching;
    if (std::isfinite(m.maxDistance) || m.maxAccepted != std::numeric_limits<std::size_t>::max() || !m.targets.empty())
        throw InputError(
            "farthest point sampling: the kernel's stop criteria (maxDistance, maxAccepted, targets) must be off");
    for (std::size_t i = 0; i < o.initialPoints.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if ((o.initialPoints[i] - o.initialPoints[j]).norm() <= 1e-12 * g.spacing)
                throw InputError("farthest point sampling: initial point " + std::to_string(i) + " " +
                                 pointText(o.initialPoints[i]) + " repeats point " + std::to_string(j));
}

}  // namespace

struct FarthestPointSampler::Impl {
    const core::MetricField* metric = nullptr;
    FarthestPointOptions opt;
    fastmarch::FastMarcher fm;
    detail::BlockMax bm;
    std::vector<Point2> points;
    std::vector<double> eps;
    std::size_t touched = 0, accepted = 0, inside = 0;
    bool started = false;

    Impl(const core::MetricField& m, FarthestPointOptions o, const core::Grid2<std::uint8_t>* mask)
        : metric(&m), opt(std::move(o)), fm(m, opt.marching, mask) {
        const fastmarch::StencilField& st = fm.stencils();
        for (std::size_t x = 0; x < st.geometry().size(); ++x) inside += st.inside(x) ? 1 : 0;
        validateOptions(opt, inside, st.geometry());
    }

    double currentEps() const { return eps.empty() ? std::numeric_limits<double>::infinity() : eps.back(); }

    std::size_t insertPoint(const Point2& p) {
        fm.insert(fastmarch::Source{p, int(points.size()), 0.0});
        touched += fm.touchedInPropagation();
        accepted += fm.acceptedInPropagation();
        points.push_back(p);
        eps.push_back(std::max(0.0, bm.top(fm.distance()).value));
        return fm.touchedInPropagation();
    }

    // Inside node nearest the centre of the grid rectangle (smallest index on ties).
    Point2 deterministicStart() const {
        const GridGeometry& g = fm.stencils().geometry();
        const Point2 centre = 0.5 * (g.minCorner() + g.maxCorner());
        std::size_t best = 0;
        double bestD = std::numeric_limits<double>::infinity();
        for (std::size_t x = 0; x < g.size(); ++x) {
            if (!fm.stencils().inside(x)) continue;
            const double d = (g.position(x) - centre).squaredNorm();
            if (d < bestD) bestD = d, best = x;
        }
        return g.position(best);
    }

    // The farthest node, or its foot on the nearest side of the rectangle when that is closer
    // than snapToSides x eps in the metric (and the foot is not a sample yet).
    Point2 nextPoint(std::size_t node, double eps) const {
        const GridGeometry& g = fm.stencils().geometry();
        const Point2 p = g.position(node);
        if (!(opt.snapToSides > 0) || !std::isfinite(eps)) return p;
        Point2 best = p;
        double bestD = opt.snapToSides * eps;
        for (int side = 0; side < 4; ++side) {
            const detail::SideFoot f = detail::sideFoot(g, p, side, metric->node(node));
            if (f.distance > 0 && f.distance < bestD && fm.stencils().inside(f.node) && fm.distance()[f.node] > 0)
                bestD = f.distance, best = g.position(f.node);
        }
        return best;
    }

    SamplingStop reason() const {
        if (!started) return SamplingStop::NotStarted;
        if (opt.maxPoints > 0 && points.size() >= opt.maxPoints) return SamplingStop::PointCount;
        const double e = currentEps();
        if (opt.targetEps && e <= *opt.targetEps) return SamplingStop::CoveringRadius;
        if (e == 0 || points.size() >= inside) return SamplingStop::AllNodes;
        return SamplingStop::Running;
    }
};

FarthestPointSampler::FarthestPointSampler(const core::MetricField& metric, FarthestPointOptions options,
                                           const core::Grid2<std::uint8_t>* mask)
    : impl_(std::make_unique<Impl>(metric, std::move(options), mask)) {}

FarthestPointSampler::~FarthestPointSampler() = default;
FarthestPointSampler::FarthestPointSampler(FarthestPointSampler&&) noexcept = default;
FarthestPointSampler& FarthestPointSampler::operator=(FarthestPointSampler&&) noexcept = default;

void FarthestPointSampler::init() {
    Impl& d = *impl_;
    d.fm.init();
    d.points.clear();
    d.eps.clear();
    d.touched = d.accepted = 0;
    d.bm.build(d.fm.distance(), d.fm.stencils(), d.opt.blockNodes);
    d.started = true;
    if (d.opt.initialPoints.empty()) {
        d.insertPoint(d.deterministicStart());
        return;
    }
    if (!d.opt.seedTogether) {
        for (const Point2& p : d.opt.initialPoints) d.insertPoint(p);
        return;
    }
    for (const Point2& p : d.opt.initialPoints) {
        d.fm.addSource(fastmarch::Source{p, int(d.points.size()), 0.0});
        d.points.push_back(p);
    }
    d.fm.run();
    d.touched += d.fm.touchedInPropagation();
    d.accepted += d.fm.acceptedInPropagation();
    d.eps.assign(d.points.size(), std::max(0.0, d.bm.top(d.fm.distance()).value));
}

bool FarthestPointSampler::step() {
    Impl& d = *impl_;
    if (!d.started) throw std::logic_error("FarthestPointSampler::step() before init()");
    if (done()) return false;
    const detail::BlockMax::Entry t = d.bm.top(d.fm.distance());
    d.insertPoint(d.nextPoint(std::size_t(t.node), t.value));
    return true;
}

bool FarthestPointSampler::done() const {
    const SamplingStop s = stopReason();
    return s != SamplingStop::Running && s != SamplingStop::NotStarted;
}

SamplingStop FarthestPointSampler::run() {
    if (!impl_->started) init();
    while (step()) {}
    return stopReason();
}

std::size_t FarthestPointSampler::insert(const Point2& p) {
    if (!impl_->started) throw std::logic_error("FarthestPointSampler::insert() before init()");
    return impl_->insertPoint(p);
}

SamplingStop FarthestPointSampler::stopReason() const { return impl_->reason(); }
double FarthestPointSampler::eps() const { return impl_->currentEps(); }

std::pair<std::size_t, double> FarthestPointSampler::farthest() const {
    // top() only repairs stale blocks; the observable maximum does not change.
    const detail::BlockMax::Entry t = const_cast<Impl&>(*impl_).bm.top(impl_->fm.distance());
    return {std::size_t(t.node), t.value};
}

const std::vector<Point2>& FarthestPointSampler::points() const { return impl_->points; }
const std::vector<double>& FarthestPointSampler::epsHistory() const { return impl_->eps; }
std::size_t FarthestPointSampler::nodesTouched() const { return impl_->touched; }
std::size_t FarthestPointSampler::insideNodes() const { return impl_->inside; }
const fastmarch::FastMarcher& FarthestPointSampler::marcher() const { return impl_->fm; }
fastmarch::FastMarcher& FarthestPointSampler::marcher() { return impl_->fm; }

std::size_t FarthestPointSampler::memoryBytes() const {
    const Impl& d = *impl_;
    return d.fm.memoryBytes() + d.bm.memoryBytes() + d.points.capacity() * sizeof(Point2) +
           d.eps.capacity() * sizeof(double);
}

FarthestPointResult FarthestPointSampler::result() const {
    const Impl& d = *impl_;
    FarthestPointResult r;
    r.points = d.points;
    r.eps = d.eps;
    r.nodesTouched = d.touched;
    r.nodesAccepted = d.accepted;
    r.blockRescans = d.bm.rescans();
    r.stop = stopReason();
    r.field = d.fm.result();
    return r;
}

FarthestPointResult farthestPointSampling(const core::MetricField& metric, const FarthestPointOptions& options,
                                          const core::Grid2<std::uint8_t>* mask) {
    FarthestPointSampler s(metric, options, mask);
    s.run();
    return s.result();
}

const char* toString(SamplingStop s) {
    switch (s) {
        case SamplingStop::NotStarted:
            return "not started";
        case SamplingStop::Running:
            return "running";
        case SamplingStop::PointCount:
            return "point count reached";
        case SamplingStop::CoveringRadius:
            return "covering radius reached";
        case SamplingStop::AllNodes:
            return "every node is a sample";
    }
    return "?";
}

}  // namespace riemesh::refine
