#include "riemesh/refine/angle_bounds.hpp"

#include "optimize_detail.hpp"
#include "riemesh/core/error.hpp"
#include "riemesh/refine/edge_flips.hpp"
#include "riemesh/refine/smoothing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace riemesh::refine {

using detail::positiveTriangle;
using detail::triangleTensor;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Angles (degrees) at the three corners of abc in the tensor m.
std::array<double, 3> cornerAngles(const Point2& a, const Point2& b, const Point2& c, const core::Tensor2& m) {
    auto angle = [&m](const Point2& u, const Point2& v) {
        const double nu = m.norm(u), nv = m.norm(v);
        if (!(nu > 0) || !(nv > 0)) return 0.0;
        return std::acos(std::clamp(m.dot(u, v) / (nu * nv), -1.0, 1.0)) * 180 / kPi;
    };
    return {angle(b - a, c - a), angle(c - b, a - b), angle(a - c, b - c)};
}

std::array<double, 3> triangleAngles(const HalfEdgeMesh& m, const core::MetricField* metric, int t) {
    const auto& x = m.triangle(t);
    return cornerAngles(m.position(x[0]), m.position(x[1]), m.position(x[2]), triangleTensor(m, metric, t));
}

/// Smallest and largest angle of the triangles around v (except those containing `skip`)
/// with v moved to q; {-1, 181} when one would be inverted.
std::pair<double, double> starAngleRange(const HalfEdgeMesh& m, const core::MetricField* metric, int v, int skip,
                                         const Point2& q) {
    double lo = 180, hi = 0;
    bool ok = true;
    const core::Tensor2 mq = detail::metricAt(metric, q);
    m.forEachOutgoing(v, [&](int h) {
        const int b = m.target(h), c = m.target(HalfEdgeMesh::next(h));
        if (b == skip || c == skip) return;
        const Point2 &pb = m.position(b), &pc = m.position(c);
        if (!positiveTriangle(q, pb, pc)) ok = false;
        const core::Tensor2 mt =
            detail::meanTensor(mq, detail::vertexTensor(m, metric, b), detail::vertexTensor(m, metric, c));
        const auto ang = cornerAngles(q, pb, pc, mt);
        lo = std::min({lo, ang[0], ang[1], ang[2]});
        hi = std::max({hi, ang[0], ang[1], ang[2]});
    });
    return ok ? std::pair(lo, hi) : std::pair(-1.0, 181.0);
}

/// Removes the large angle of triangle t (corner k): flip the opposite edge when that lowers the
/// pair's largest angle, else split it at the metric foot of the altitude. Returns 1 for a flip, 2 for a split;
/// the corners of the changed triangles are appended to `touched`.
int fixLargeAngle(HalfEdgeMesh& m, const core::MetricField* metric, int t, int k, std::vector<int>& touched) {
    const int h = 3 * t + (k + 1) % 3;  // the edge opposite corner k
    const int g = m.twin(h);
    const auto& x = m.triangle(t);
    touched.insert(touched.end(), {x[0], x[1], x[2]});
    if (g >= 0) touched.push_back(m.origin(HalfEdgeMesh::prev(g)));
    if (g >= 0 && m.canFlip(h)) {
        const auto a0 = triangleAngles(m, metric, t), a1 = triangleAngles(m, metric, g / 3);
        const double before =
            std::max(*std::max_element(a0.begin(), a0.end()), *std::max_element(a1.begin(), a1.end()));
        const int a = m.origin(h), b = m.target(h), c = m.origin(HalfEdgeMesh::prev(h)),
                  d = m.origin(HalfEdgeMesh::prev(g));
        const Point2 &pa = m.position(a), &pb = m.position(b), &pc = m.position(c), &pd = m.position(d);
        const auto n0 = cornerAngles(pa, pd, pc, triangleTensor(m, metric, a, d, c));
        const auto n1 = cornerAngles(pd, pb, pc, triangleTensor(m, metric, d, b, c));
        const double after = std::max(*std::max_element(n0.begin(), n0.end()), *std::max_element(n1.begin(), n1.end()));
        if (after < before && m.flip(h)) return 1;
    }
    const int a = m.origin(h), b = m.target(h), c = m.origin(HalfEdgeMesh::prev(h));
    const Point2 &pa = m.position(a), &pb = m.position(b), &pc = m.position(c);
    const core::Tensor2 mt = triangleTensor(m, metric, t);
    const Point2 e = pb - pa;
    const double tau = std::clamp(mt.dot(pc - pa, e) / std::max(mt.quad(e), 1e-300), 0.25, 0.75);
    const Point2 q = m.splitPoint(h, pa + tau * e);
    bool ok = positiveTriangle(pa, q, pc) && positiveTriangle(q, pb, pc);
    if (g >= 0) {
        const Point2& pd = m.position(m.origin(HalfEdgeMesh::prev(g)));
        ok = ok && positiveTriangle(pb, q, pd) && positiveTriangle(q, pa, pd);
    }
    if (!ok) return 0;
    touched.push_back(m.split(h, q));
    return 2;
}

/// Collapses the shortest edge of triangle t when that raises the worst angle around it.
/// The kept vertex (a corner of every changed triangle) is appended to `touched`.
bool fixSmallAngle(HalfEdgeMesh& m, const core::MetricField* metric, int t, double oldMin, double maxBound,
                   std::vector<int>& touched) {
    const auto& x = m.triangle(t);
    const core::Tensor2 mt = triangleTensor(m, metric, t);
    int k = 0;  // edge k runs from corner k to corner k + 1
    double best = 1e300;
    for (int j = 0; j < 3; ++j) {
        const double l = mt.quad(m.position(x[std::size_t((j + 1) % 3)]) - m.position(x[std::size_t(j)]));
        if (l < best) best = l, k = j;
    }
    const int u = x[std::size_t(k)], w = x[std::size_t((k + 1) % 3)];
    for (auto [a, b] : {std::pair(u, w), std::pair(w, u)}) {
        if (!m.collapseAllowed(a, b)) continue;
        const Point2 q = m.collapsePoint(a, b, 0.5 * (m.position(a) + m.position(b)));
        auto [lo, hi] = starAngleRange(m, metric, a, b, q);
        if (q != m.position(b)) {
            const auto [lo2, hi2] = starAngleRange(m, metric, b, a, q);
            lo = std::min(lo, lo2);
            hi = std::max(hi, hi2);
        }
        if (lo > oldMin && hi <= std::max(maxBound, 0.0) && m.collapse(a, b, q)) {
            touched.push_back(b);
            return true;
        }
    }
    return false;
}

}  // namespace

std::size_t countBadAngles(const HalfEdgeMesh& m, const core::MetricField* metric, double minDeg, double maxDeg) {
    std::size_t bad = 0;
    for (int t = 0; t < m.triangleSlots(); ++t) {
        if (!m.triangleAlive(t)) continue;
        const auto a = triangleAngles(m, metric, t);
        if (*std::min_element(a.begin(), a.end()) < minDeg || *std::max_element(a.begin(), a.end()) > maxDeg) ++bad;
    }
    return bad;
}

namespace {

bool outside(const std::array<double, 3>& a, double minDeg, double maxDeg) {
    return *std::min_element(a.begin(), a.end()) < minDeg || *std::max_element(a.begin(), a.end()) > maxDeg;
}

/// `list` plus the live triangles around `vertices`, sorted, each once, dead slots dropped.
std::vector<int> withTrianglesAround(const HalfEdgeMesh& m, std::vector<int> list, const std::vector<int>& vertices) {
    for (int v : vertices)
        if (m.vertexAlive(v)) m.forEachOutgoing(v, [&](int h) { list.push_back(h / 3); });
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    std::erase_if(list, [&](int t) { return !m.triangleAlive(t); });
    return list;
}

/// One round of repairs on the triangles in `todo` (every live triangle when null): flips, large-angle then
/// small-angle fixes, flips and smoothing; returns the number of edits and appends to `touched` the
/// corners of every triangle the round changed.
std::size_t repairRound(HalfEdgeMesh& m, const core::MetricField* metric, const AngleBoundsOptions& o,
                        const std::vector<int>* todo, std::vector<int>& touched, AngleBoundsResult& r) {
    const auto all = [&] {
        std::vector<int> t;
        for (int k = 0; k < m.triangleSlots(); ++k)
            if (m.triangleAlive(k)) t.push_back(k);
        return t;
    };
    const auto flips = [&] {
        if (!todo) return flipEdges(m, metric, FlipOptions{}).flips;
        const std::vector<int> around = touched;
        return flipEdgesNear(m, metric, FlipOptions{}, around, &touched).flips;
    };
    std::size_t ops = flips();
    r.flips += ops;
    for (int t : todo ? withTrianglesAround(m, *todo, touched) : all()) {
        if (!m.triangleAlive(t)) continue;
        const auto a = triangleAngles(m, metric, t);
        const int k = int(std::max_element(a.begin(), a.end()) - a.begin());
        if (a[std::size_t(k)] <= o.maxAngleDeg) continue;
        const int done = fixLargeAngle(m, metric, t, k, touched);
        r.flips += done == 1;
        r.splits += done == 2;
        ops += done != 0;
    }
    for (int t : todo ? withTrianglesAround(m, *todo, touched) : all()) {
        if (!m.triangleAlive(t)) continue;
        const auto a = triangleAngles(m, metric, t);
        const double lo = *std::min_element(a.begin(), a.end());
        if (lo >= o.minAngleDeg || !fixSmallAngle(m, metric, t, lo, std::max(o.maxAngleDeg, 90.0), touched)) continue;
        ++r.collapses;
        ++ops;
    }
    r.flips += flips();
    if (o.smoothingIterations > 0) {
        SmoothingOptions s;
        s.maxIterations = o.smoothingIterations;
        Smoother sm(m, metric, s);
        if (todo) sm.init(touched);
        r.flips += sm.run().flips;
        touched.insert(touched.end(), sm.touchedVertices().begin(), sm.touchedVertices().end());
    }
    return ops;
}

}  // namespace

AngleBoundsResult removeBadAngles(HalfEdgeMesh& m, const core::MetricField* metric, const AngleBoundsOptions& o) {
    if (!(o.minAngleDeg >= 0 && o.minAngleDeg < 60) || !(o.maxAngleDeg > 60 && o.maxAngleDeg <= 180))
        throw core::InputError("angle bounds: need 0 <= min < 60 < max <= 180 degrees, got " +
                               std::to_string(o.minAngleDeg) + ", " + std::to_string(o.maxAngleDeg));
    AngleBoundsResult r;
    // The bad triangles, kept exact round by round: a triangle none of whose corners a round
    // touched kept its angles, so only the bad ones and those around the touched corners are measured.
    std::vector<int> bad;
    for (int t = 0; t < m.triangleSlots(); ++t)
        if (m.triangleAlive(t) && outside(triangleAngles(m, metric, t), o.minAngleDeg, o.maxAngleDeg)) bad.push_back(t);
    r.badBefore = r.badAfter = bad.size();
    std::size_t best = r.badBefore;
    int stale = 0;
    while (r.badAfter > 0 && r.iterations < o.maxIterations) {
        ++r.iterations;
        std::vector<int> touched;
        for (int t : bad) touched.insert(touched.end(), m.triangle(t).begin(), m.triangle(t).end());
        const std::size_t ops = repairRound(m, metric, o, o.local ? &bad : nullptr, touched, r);
        if (o.local) {
            bad = withTrianglesAround(m, std::move(bad), touched);
            std::erase_if(bad,
                          [&](int t) { return !outside(triangleAngles(m, metric, t), o.minAngleDeg, o.maxAngleDeg); });
            r.badAfter = bad.size();
        } else {
            r.badAfter = countBadAngles(m, metric, o.minAngleDeg, o.maxAngleDeg);
            bad.clear();
            for (int t = 0; t < m.triangleSlots(); ++t)
                if (m.triangleAlive(t) && outside(triangleAngles(m, metric, t), o.minAngleDeg, o.maxAngleDeg))
                    bad.push_back(t);
        }
        stale = r.badAfter < best ? 0 : stale + 1;
        best = std::min(best, r.badAfter);
        if (ops == 0 || stale >= 2) break;
    }
    r.stop = r.badAfter == 0                   ? OptimizeStop::Converged
             : r.iterations >= o.maxIterations ? OptimizeStop::MaxIterations
                                               : OptimizeStop::NoProgress;
    return r;
}

AngleBoundsResult removeBadAngles(core::TriMesh& mesh, const core::MetricField* metric, const AngleBoundsOptions& o) {
    return detail::editInPlace(mesh, o.topology, [&](HalfEdgeMesh& m) { return removeBadAngles(m, metric, o); });
}

}  // namespace riemesh::refine
