#include "riemesh/refine/geodesic_lloyd.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/fastmarch/fast_marching.hpp"

#include <algorithm>
#include <stdexcept>
#include <cmath>
#include <string>

namespace riemesh::refine {

using core::InputError;
using core::Point2;
using core::Tensor2;

const char* toString(LloydStop s) {
    switch (s) {
        case LloydStop::NotStarted:
            return "not started";
        case LloydStop::Running:
            return "running";
        case LloydStop::Converged:
            return "converged";
        case LloydStop::MaxIterations:
            return "iteration budget reached";
        case LloydStop::NoDescent:
            return "no descent";
    }
    return "?";
}

namespace {

/// The marcher options of Lloyd: the radix heap (the same fields as the 4-ary heap, about 14 %
/// less CPU per march on the BAMG square, docs/figures.md).
fastmarch::FastMarchOptions marchOptions() {
    fastmarch::FastMarchOptions o;
    o.heap = fastmarch::HeapKind::Radix;
    return o;
}

fastmarch::FastMarchResult marchFrom(const DomainCanvas& cv, const std::vector<MeshPoint>& pts) {
    std::vector<fastmarch::Source> src;
    src.reserve(pts.size());
    for (const MeshPoint& p : pts) src.push_back(fastmarch::Source{p.position});
    return fastmarch::fastMarch(cv.metric, src, marchOptions(), &cv.mask);
}

/// The same with a reused marcher (its stencils are built once).
fastmarch::FastMarchResult marchFrom(fastmarch::FastMarcher& fm, const std::vector<MeshPoint>& pts) {
    fm.init();
    for (const MeshPoint& p : pts) fm.addSource(fastmarch::Source{p.position});
    fm.run();
    return fm.result();
}

/// Riemannian area of a canvas node's cell: sqrt(det M) h^2.
double nodeArea(const DomainCanvas& cv, std::size_t k) {
    const double h = cv.geometry().spacing;
    return std::sqrt(std::max(cv.metric.node(k).det(), 0.0)) * h * h;
}

double energyOf(const DomainCanvas& cv, const fastmarch::FastMarchResult& f) {
    double e = 0;
    const auto& U = f.distance.data();
    for (std::size_t k = 0; k < U.size(); ++k)
        if (cv.inside[k] && std::isfinite(U[k])) e += U[k] * U[k] * nodeArea(cv, k);
    return e;
}

}  // namespace

double lloydEnergy(const DomainCanvas& canvas, const std::vector<MeshPoint>& points) {
    return energyOf(canvas, marchFrom(canvas, points));
}

struct GeodesicLloyd::Impl {
    const core::Domain* domain;
    const DomainCanvas* cv;
    LloydOptions opt;
    std::vector<MeshPoint> input, points;
    std::vector<char> fixed;
    std::vector<double> energy, alphas;
    std::vector<std::vector<int>> bySegment;  ///< Segment points of each input segment, by t
    fastmarch::FastMarchResult field;
    std::unique_ptr<fastmarch::FastMarcher> fm;  ///< built once (stencils), re-initialised per march
    LloydStop stop = LloydStop::NotStarted;
    int iterations = 0;
    std::size_t remarched = 0;

    void sortSegments() {
        bySegment.assign(domain->segments().size(), {});
        for (std::size_t i = 0; i < points.size(); ++i)
            if (points[i].kind == PointKind::Segment) bySegment[std::size_t(points[i].segment)].push_back(int(i));
        for (auto& list : bySegment)
            std::sort(list.begin(), list.end(),
                      [&](int a, int b) { return points[std::size_t(a)].t < points[std::size_t(b)].t; });
    }
    std::vector<MeshPoint> targets() const;
    std::vector<MeshPoint> blend(const std::vector<MeshPoint>& target, double alpha) const;
    fastmarch::FastMarchResult march(const std::vector<MeshPoint>& trial);
    void iterate();
};

/// The constrained geodesic centre of every cell (see the file comment, steps 1-2).
std::vector<MeshPoint> GeodesicLloyd::Impl::targets() const {
    const std::size_t n = points.size();
    std::vector<Tensor2> A(n, Tensor2(0, 0, 0));
    std::vector<Point2> b(n, Point2(0, 0));
    const auto& L = field.labels.data();
    const core::GridGeometry& g = cv->geometry();
    for (std::size_t k = 0; k < L.size(); ++k) {
        if (!cv->inside[k] || L[k] < 0) continue;
        const Tensor2 wm = cv->metric.node(k) * nodeArea(*cv, k);
        A[std::size_t(L[k])] = A[std::size_t(L[k])] + wm;
        b[std::size_t(L[k])] += wm.apply(g.position(k));
    }
    std::vector<MeshPoint> out = points;
    for (const auto& list : bySegment)
        for (std::size_t j = 0; j < list.size(); ++j) {
            const std::size_t i = std::size_t(list[j]);
            if (fixed[i] || A[i].trace() <= 0) continue;
            const auto& sg = domain->segments()[std::size_t(points[i].segment)];
            const Point2& a = domain->vertices()[std::size_t(sg.a)];
            const Point2 d = domain->vertices()[std::size_t(sg.b)] - a;
            double t = d.dot(b[i] - A[i].apply(a)) / A[i].quad(d);
            const double tPrev = j > 0 ? points[std::size_t(list[j - 1])].t : 0.0;
            const double tNext = j + 1 < list.size() ? points[std::size_t(list[j + 1])].t : 1.0;
            t = std::clamp(t, 0.5 * (tPrev + points[i].t), 0.5 * (points[i].t + tNext));
            out[i].t = t;
            out[i].position = a + t * d;
        }
    for (std::size_t i = 0; i < n; ++i) {
        if (points[i].kind != PointKind::Interior || fixed[i] || !(A[i].det() > 0)) continue;
        const Point2 x = A[i].inverse().apply(b[i]);
        if (domain->contains(x)) out[i].position = x;
    }
    return out;
}

/// Points moved by alpha toward their targets (interior moves that leave the domain stay).
std::vector<MeshPoint> GeodesicLloyd::Impl::blend(const std::vector<MeshPoint>& target, double alpha) const {
    std::vector<MeshPoint> out = points;
    const double minMove = opt.minMove * cv->geometry().spacing;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if ((target[i].position - points[i].position).norm() * alpha <= minMove) continue;
        if (points[i].kind == PointKind::Segment) {
            const double t = points[i].t + alpha * (target[i].t - points[i].t);
            const auto& sg = domain->segments()[std::size_t(points[i].segment)];
            const Point2& a = domain->vertices()[std::size_t(sg.a)];
            out[i].t = t;
            out[i].position = a + t * (domain->vertices()[std::size_t(sg.b)] - a);
        } else if (points[i].kind == PointKind::Interior) {
            const Point2 x = points[i].position + alpha * (target[i].position - points[i].position);
            if (domain->contains(x)) out[i].position = x;
        }
    }
    return out;
}

/// The field of a trial: a local re-march of the cells that changed (see the file comment), or
/// a full march when they cover most of the canvas. Leaves the marcher holding the trial.
fastmarch::FastMarchResult GeodesicLloyd::Impl::march(const std::vector<MeshPoint>& trial) {
    const std::size_t n = points.size();
    std::vector<char> redo(n, 0);
    for (std::size_t i = 0; i < n; ++i) redo[i] = trial[i].position != points[i].position;
    const std::vector<char> moved = redo;
    const core::GridGeometry& g = cv->geometry();
    const auto& L = field.labels.data();
    auto touch = [&](std::int32_t a, std::int32_t b) {
        if (a < 0 || b < 0 || a == b) return;
        if (moved[std::size_t(a)]) redo[std::size_t(b)] = 1;
        if (moved[std::size_t(b)]) redo[std::size_t(a)] = 1;
    };
    for (int r = 0; r < g.height; ++r)
        for (int c = 0; c < g.width; ++c) {
            const std::int32_t a = L[g.index(r, c)];
            if (c + 1 < g.width) touch(a, L[g.index(r, c + 1)]);
            if (r + 1 < g.height) {
                touch(a, L[g.index(r + 1, c)]);
                if (c + 1 < g.width) touch(a, L[g.index(r + 1, c + 1)]);
                if (c > 0) touch(a, L[g.index(r + 1, c - 1)]);
            }
        }
    std::vector<std::uint32_t> nodes;
    for (std::size_t k = 0; k < L.size(); ++k)
        if (L[k] >= 0 && redo[std::size_t(L[k])]) nodes.push_back(std::uint32_t(k));
    if (!opt.localUpdates || double(nodes.size()) > opt.maxLocalShare * double(L.size())) {
        remarched += g.size();
        return marchFrom(*fm, trial);
    }
    remarched += nodes.size();
    fm->reopen(nodes);
    for (std::size_t i = 0; i < n; ++i)
        if (redo[i]) fm->addSource(fastmarch::Source{trial[i].position, int(i)});
    fm->run();
    return fm->result();
}

void GeodesicLloyd::Impl::iterate() {
    ++iterations;
    const std::vector<MeshPoint> target = targets();
    const double e0 = energy.back();
    double alpha = 1;
    for (int k = 0; k <= opt.maxBacktracks; ++k, alpha *= 0.5) {
        std::vector<MeshPoint> trial = blend(target, alpha);
        fastmarch::FastMarchResult f = march(trial);
        const double e = energyOf(*cv, f);
        if (e <= e0) {
            points = std::move(trial);
            field = std::move(f);
            energy.push_back(e);
            alphas.push_back(alpha);
            if (e0 - e <= opt.relativeTolerance * e0)
                stop = LloydStop::Converged;
            else if (iterations >= opt.maxIterations)
                stop = LloydStop::MaxIterations;
            return;
        }
        fm->restore(field);
    }
    stop = LloydStop::NoDescent;
}

GeodesicLloyd::GeodesicLloyd(const core::Domain& domain, const DomainCanvas& canvas, std::vector<MeshPoint> points,
                             LloydOptions options, std::vector<char> fixed)
    : impl_(std::make_unique<Impl>()) {
    if (options.maxIterations < 0) throw InputError("Lloyd: maxIterations must be >= 0");
    if (options.maxBacktracks < 0) throw InputError("Lloyd: maxBacktracks must be >= 0");
    if (!(options.relativeTolerance >= 0)) throw InputError("Lloyd: relativeTolerance must be >= 0");
    if (!(options.minMove >= 0)) throw InputError("Lloyd: minMove must be >= 0");
    if (!(options.maxLocalShare >= 0 && options.maxLocalShare <= 1))
        throw InputError("Lloyd: maxLocalShare must be in [0, 1]");
    if (!fixed.empty() && fixed.size() != points.size())
        throw InputError("Lloyd: " + std::to_string(fixed.size()) + " fixed flags for " +
                         std::to_string(points.size()) + " points");
    if (points.empty()) throw InputError("Lloyd: no points");
    for (const MeshPoint& p : points)
        if (p.kind == PointKind::Segment && (p.segment < 0 || std::size_t(p.segment) >= domain.segments().size()))
            throw InputError("Lloyd: a boundary point names segment " + std::to_string(p.segment));
    Impl& d = *impl_;
    d.domain = &domain;
    d.cv = &canvas;
    d.opt = options;
    d.input = std::move(points);
    d.fixed = fixed.empty() ? std::vector<char>(d.input.size(), 0) : std::move(fixed);
}
GeodesicLloyd::~GeodesicLloyd() = default;
GeodesicLloyd::GeodesicLloyd(GeodesicLloyd&&) noexcept = default;
GeodesicLloyd& GeodesicLloyd::operator=(GeodesicLloyd&&) noexcept = default;

void GeodesicLloyd::init() {
    Impl& d = *impl_;
    d.points = d.input;
    d.sortSegments();
    if (!d.fm) d.fm = std::make_unique<fastmarch::FastMarcher>(d.cv->metric, marchOptions(), &d.cv->mask);
    d.field = marchFrom(*d.fm, d.points);
    d.remarched = d.cv->geometry().size();
    d.energy = {energyOf(*d.cv, d.field)};
    d.alphas.clear();
    d.iterations = 0;
    d.stop = d.opt.maxIterations == 0 ? LloydStop::MaxIterations : LloydStop::Running;
}

bool GeodesicLloyd::step() {
    if (impl_->stop == LloydStop::NotStarted) throw std::logic_error("GeodesicLloyd::step() before init()");
    if (done()) return false;
    impl_->iterate();
    return true;
}

bool GeodesicLloyd::done() const { return impl_->stop != LloydStop::Running && impl_->stop != LloydStop::NotStarted; }

LloydStop GeodesicLloyd::run() {
    if (impl_->stop == LloydStop::NotStarted) init();
    while (step()) {}
    return impl_->stop;
}

LloydStop GeodesicLloyd::stopReason() const { return impl_->stop; }
const std::vector<MeshPoint>& GeodesicLloyd::points() const { return impl_->points; }
const std::vector<double>& GeodesicLloyd::energy() const { return impl_->energy; }

LloydResult GeodesicLloyd::result() const {
    return LloydResult{impl_->points, impl_->energy, impl_->alphas, impl_->stop, impl_->iterations, impl_->remarched};
}

LloydResult geodesicLloyd(const core::Domain& domain, const DomainCanvas& canvas, const std::vector<MeshPoint>& points,
                          const LloydOptions& options, const std::vector<char>& fixed) {
    GeodesicLloyd l(domain, canvas, points, options, fixed);
    l.run();
    return l.result();
}

}  // namespace riemesh::refine
