#include "riemesh/refine/smoothing.hpp"

#include "optimize_detail.hpp"

#include <algorithm>
#include <stdexcept>
#include <cmath>
#include <limits>

namespace riemesh::refine {

using detail::meanTensor;
using detail::metricQuality;
using detail::positiveTriangle;
using detail::triangleTensor;

namespace {

/// Area in the metric times the offset of the metric circumcentre from a:
/// |T|_M (c - a), bounded even when abc is nearly flat. Returns |T|_M in `weight`.
Point2 weightedCircumOffset(const Point2& a, const Point2& b, const Point2& c, const core::Tensor2& m, double& weight) {
    const Point2 u = b - a, w = c - a;
    const double cross = u.x() * w.y() - u.y() * w.x();
    const double sdet = std::sqrt(std::max(m.det(), 0.0));
    weight = 0.5 * cross * sdet;
    // Solve [u^T M; w^T M] x = [|u|^2_M; |w|^2_M] / 2 by the adjugate: det = det(M) cross.
    const Point2 mu = m.apply(u), mw = m.apply(w);
    const double ru = 0.5 * m.quad(u), rw = 0.5 * m.quad(w);
    const Point2 adjRhs(mw.y() * ru - mu.y() * rw, -mw.x() * ru + mu.x() * rw);
    // weight * x = 0.5 cross sdet * adjRhs / (det(M) cross) = adjRhs / (2 sdet)
    return sdet > 0 ? Point2(adjRhs / (2 * sdet)) : Point2(0, 0);
}

}  // namespace

double odtTriangleEnergy(const Point2& a, const Point2& b, const Point2& c, const core::Tensor2& m) {
    const double area = 0.5 * core::orient2d(a, b, c) * std::sqrt(std::max(m.det(), 0.0));
    if (!(area > 0)) return 0;
    return area * (m.quad(b - a) + m.quad(c - b) + m.quad(a - c)) / 12.0;
}

double cptTriangleEnergy(const Point2& a, const Point2& b, const Point2& c, const core::Tensor2& m) {
    return 5.0 * odtTriangleEnergy(a, b, c, m);
}

Point2 metricCircumcentre(const Point2& a, const Point2& b, const Point2& c, const core::Tensor2& m) {
    double w = 0;
    const Point2 off = weightedCircumOffset(a, b, c, m, w);
    if (!(std::abs(w) > 0)) return (a + b + c) / 3.0;
    return a + off / w;
}

double smoothingEnergy(const HalfEdgeMesh& mesh, const core::MetricField* metric, SmoothingMethod method) {
    double e = 0;
    for (int t = 0; t < mesh.triangleSlots(); ++t) {
        if (!mesh.triangleAlive(t)) continue;
        const auto& x = mesh.triangle(t);
        const Point2 &a = mesh.position(x[0]), &b = mesh.position(x[1]), &c = mesh.position(x[2]);
        e += odtTriangleEnergy(a, b, c, triangleTensor(mesh, metric, t));
    }
    return method == SmoothingMethod::Cpt ? 5 * e : e;
}

double smoothingEnergy(const core::TriMesh& mesh, const core::MetricField* metric, SmoothingMethod method) {
    std::vector<core::Tensor2> tensors;  // per vertex, as HalfEdgeMesh::vertexMetric caches them
    if (metric)
        for (const Point2& p : mesh.vertices) tensors.push_back(metric->at(p));
    const auto tensor = [&](int v) { return metric ? tensors[std::size_t(v)] : core::Tensor2::identity(); };
    double e = 0;
    for (const auto& x : mesh.triangles) {
        const Point2 &a = mesh.vertices[std::size_t(x[0])], &b = mesh.vertices[std::size_t(x[1])],
                     &c = mesh.vertices[std::size_t(x[2])];
        e += odtTriangleEnergy(a, b, c, meanTensor(tensor(x[0]), tensor(x[1]), tensor(x[2])));
    }
    return method == SmoothingMethod::Cpt ? 5 * e : e;
}

// ---------------------------------------------------------------- Smoother

Smoother::Smoother(HalfEdgeMesh& mesh, const core::MetricField* metric, const SmoothingOptions& options)
    : mesh_(mesh), metric_(metric), options_(options) {}

void Smoother::init() {
    result_ = {};
    result_.energies.push_back(smoothingEnergy(mesh_, metric_, options_.method));
    active_.assign(std::size_t(mesh_.vertexSlots()), 1);
    start_.clear();
    region_.clear();
    touched_.clear();
    localStart_ = false;
    initialised_ = true;
    done_ = options_.maxIterations <= 0;
}

void Smoother::init(const std::vector<int>& start) {
    init();
    active_.assign(std::size_t(mesh_.vertexSlots()), 0);
    for (int v : start)
        if (v >= 0 && v < mesh_.vertexSlots()) active_[std::size_t(v)] = 1;
    start_ = start;
    localStart_ = true;
    if (options_.startRings < 0) return;
    region_ = active_;
    std::vector<int> front;
    for (int v : start)
        if (v >= 0 && v < mesh_.vertexSlots() && mesh_.vertexAlive(v)) front.push_back(v);
    for (int ring = 0; ring < options_.startRings && !front.empty(); ++ring) {
        std::vector<int> next;
        for (int v : front)
            for (int x : mesh_.neighbourVertices(v))
                if (!region_[std::size_t(x)]) region_[std::size_t(x)] = 1, next.push_back(x);
        front = std::move(next);
    }
}

double Smoother::moveVertex(int v, double& energyChange, double& shortestEdge) {
    energyChange = shortestEdge = 0;
    const VertexKind kind = mesh_.kind(v);
    if (kind == VertexKind::Corner || (kind == VertexKind::Curve && !options_.slideCurveVertices)) return 0;
    const Point2 p = mesh_.position(v);
    // The star: triangles (v, b, c), counter-clockwise, with the sum of the tensors of b and c
    // (a triangle's metric is the mean of its corners' tensors: one lookup per candidate of v).
    struct StarTriangle {
        int b, c;
        core::Tensor2 mbc;
    };
    thread_local std::vector<StarTriangle> star;
    star.clear();
    mesh_.forEachOutgoing(v, [&](int h) {
        const int b = mesh_.target(h), c = mesh_.target(HalfEdgeMesh::next(h));
        star.push_back({b, c, detail::vertexTensor(mesh_, metric_, b) + detail::vertexTensor(mesh_, metric_, c)});
    });
    const core::Tensor2 mv = detail::vertexTensor(mesh_, metric_, v);
    double shortest2 = std::numeric_limits<double>::infinity();
    for (const auto& [b, c, mbc] : star)
        shortest2 = std::min({shortest2, (mesh_.position(b) - p).squaredNorm(), (mesh_.position(c) - p).squaredNorm()});
    shortestEdge = std::sqrt(shortest2);
    double sumW = 0, e0 = 0, q0 = 1;
    Point2 sumOff(0, 0);
    for (const auto& [b, c, mbc] : star) {
        const Point2 &pb = mesh_.position(b), &pc = mesh_.position(c);
        const core::Tensor2 m = (mv + mbc) * (1.0 / 3.0);
        double w = 0;
        if (options_.method == SmoothingMethod::Odt) {
            sumOff += weightedCircumOffset(p, pb, pc, m, w);
        } else {
            w = 0.5 * core::orient2d(p, pb, pc) * std::sqrt(std::max(m.det(), 0.0));
            sumOff += w * ((pb + pc - 2 * p) / 3.0);
        }
        sumW += w;
        e0 += odtTriangleEnergy(p, pb, pc, m);
        q0 = std::min(q0, metricQuality(p, pb, pc, m));
    }
    const double qFloor = std::min(options_.minQuality, q0);
    if (!(sumW > 0)) return 0;
    const Point2 d = sumOff / sumW;
    // Candidate positions along the move, halved on failure.
    HalfEdgeMesh::CurveNeighbours cn;
    double ds = 0;
    if (kind == VertexKind::Curve) {
        cn = mesh_.curveNeighbours(v);
        if (cn.second < 0) return 0;
        const ConstraintCurve& curve = mesh_.curves()[std::size_t(cn.curve)];
        const double lo = std::min(cn.dsFirst, cn.dsSecond), hi = std::max(cn.dsFirst, cn.dsSecond);
        ds = std::clamp(d.dot(curve.tangent(cn.s)), 0.9 * lo, 0.9 * hi);
    }
    double lambda = 1;
    for (int k = 0; k <= options_.maxBacktracks; ++k, lambda *= 0.5) {
        const Point2 q = kind == VertexKind::Curve ? mesh_.curves()[std::size_t(cn.curve)].at(cn.s + lambda * ds)
                                                   : Point2(p + lambda * d);
        double e1 = 0;
        bool ok = true;
        const core::Tensor2 mq = detail::metricAt(metric_, q);
        for (const auto& [b, c, mbc] : star) {
            const Point2 &pb = mesh_.position(b), &pc = mesh_.position(c);
            const core::Tensor2 m = (mq + mbc) * (1.0 / 3.0);
            if (!positiveTriangle(q, pb, pc) || metricQuality(q, pb, pc, m) < qFloor) {
                ok = false;
                break;
            }
            e1 += odtTriangleEnergy(q, pb, pc, m);
        }
        if (!ok || !(e1 <= e0)) continue;
        energyChange = e1 - e0;
        if (kind == VertexKind::Curve)
            mesh_.slideOnCurve(v, lambda * ds);
        else
            mesh_.setPosition(v, q);
        ++result_.moves;
        return (q - p).norm();
    }
    ++result_.rejected;
    return 0;
}

double Smoother::tryFlip(int h, std::vector<int>& changed) {
    const int g = mesh_.twin(h);
    const int a = mesh_.origin(h), b = mesh_.target(h), c = mesh_.origin(HalfEdgeMesh::prev(h)),
              d = mesh_.origin(HalfEdgeMesh::prev(g));
    const Point2 &pa = mesh_.position(a), &pb = mesh_.position(b), &pc = mesh_.position(c), &pd = mesh_.position(d);
    if (!positiveTriangle(pa, pd, pc) || !positiveTriangle(pd, pb, pc)) return 0;
    const core::Tensor2 ma = detail::vertexTensor(mesh_, metric_, a), mb = detail::vertexTensor(mesh_, metric_, b),
                        mc = detail::vertexTensor(mesh_, metric_, c), md = detail::vertexTensor(mesh_, metric_, d);
    const double before =
        odtTriangleEnergy(pa, pb, pc, meanTensor(ma, mb, mc)) + odtTriangleEnergy(pb, pa, pd, meanTensor(mb, ma, md));
    const double after =
        odtTriangleEnergy(pa, pd, pc, meanTensor(ma, md, mc)) + odtTriangleEnergy(pd, pb, pc, meanTensor(md, mb, mc));
    if (!(after < before * (1 - 1e-12)) || !mesh_.flip(h)) return 0;
    changed.insert(changed.end(), {a, b, c, d});
    return after - before;
}

bool Smoother::step() {
    if (!initialised_) throw std::logic_error("Smoother::step() before init()");
    if (done_) return false;
    const std::size_t movesBefore = result_.moves;
    const std::size_t slots = std::size_t(mesh_.vertexSlots());
    // Vertices added since the last sweep are active, except in a local run (init(start)), where
    // only the start set and its neighbours are.
    active_.resize(slots, localStart_ ? 0 : 1);
    std::vector<char> next(slots, 0);
    const auto mark = [&](int v) {
        if (region_.empty() || region_[std::size_t(v)]) next[std::size_t(v)] = 1;
    };
    const auto activate = [&](int v) {
        mark(v);
        mesh_.forEachOutgoing(v, [&](int h) {
            mark(mesh_.target(h));
            mark(mesh_.target(HalfEdgeMesh::next(h)));
        });
    };
    double maxMove = 0, change = 0;  // change: the ODT energy change of the sweep, summed move by move
    std::vector<int> moved;          // vertices that moved by more than activeMove
    for (int v = 0; v < int(slots); ++v) {
        if (!mesh_.vertexAlive(v) || (options_.activeMove > 0 && !active_[std::size_t(v)])) continue;
        double de = 0, shortest = 0;
        const double d = moveVertex(v, de, shortest);
        change += de;
        maxMove = std::max(maxMove, d);
        if (d > 0) touched_.push_back(v);
        if (d > options_.activeMove * shortest) moved.push_back(v), activate(v);
    }
    std::size_t flips = 0;
    if (options_.flips) {
        std::vector<int> changed;
        const auto visit = [&](int h) {
            const double de = tryFlip(h, changed);
            if (de < 0) change += de, ++flips;
        };
        if ((result_.iterations == 0 && !localStart_) || options_.activeMove <= 0) {
            detail::forEachFlippable(mesh_, visit);
        } else {
            if (result_.iterations == 0) moved.insert(moved.end(), start_.begin(), start_.end());
            detail::EdgesNear near;
            for (int h : near.collect(mesh_, moved))
                if (detail::EdgesNear::stillFlippable(mesh_, h)) visit(h);
        }
        for (int v : changed) activate(v);
        touched_.insert(touched_.end(), changed.begin(), changed.end());
    }
    active_ = std::move(next);
    result_.flips += flips;
    result_.lastMaxMove = maxMove;
    const double before = result_.energies.back();
    const double now = before + (options_.method == SmoothingMethod::Cpt ? 5 : 1) * change;
    result_.energies.push_back(now);
    ++result_.iterations;
    if (result_.moves == movesBefore && flips == 0) {
        result_.stop = OptimizeStop::Converged;
        done_ = true;
    } else if (options_.relativeTolerance > 0 && before - now <= options_.relativeTolerance * before) {
        result_.stop = OptimizeStop::Converged;
        done_ = true;
    } else if (result_.iterations >= options_.maxIterations) {
        result_.stop = OptimizeStop::MaxIterations;
        done_ = true;
    }
    return true;
}

const SmoothingResult& Smoother::run() {
    if (!initialised_) init();
    while (step()) {}
    return result_;
}

SmoothingResult smoothMesh(core::TriMesh& mesh, const core::MetricField* metric, const SmoothingOptions& options) {
    return detail::editInPlace(mesh, options.topology,
                               [&](HalfEdgeMesh& m) { return Smoother(m, metric, options).run(); });
}

}  // namespace riemesh::refine
