#include "riemesh/refine/edge_flips.hpp"

#include "optimize_detail.hpp"

#include <algorithm>
#include <cmath>

namespace riemesh::refine {

using detail::positiveTriangle;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// The quad of edge h: a -> b with apex c on the left and d on the right.
struct Quad {
    int a, b, c, d;
};

Quad quadOf(const HalfEdgeMesh& m, int h) {
    return {m.origin(h), m.target(h), m.origin(HalfEdgeMesh::prev(h)), m.origin(HalfEdgeMesh::prev(m.twin(h)))};
}

/// The smaller metric quality of triangles (p0, p1, p2) and (q0, q1, q2) of the mesh (vertex indices).
double pairMinQuality(const HalfEdgeMesh& m, int p0, int p1, int p2, int q0, int q1, int q2,
                      const core::MetricField* metric) {
    const auto quality = [&](int a, int b, int c) {
        return core::triangleQuality(m.position(a), m.position(b), m.position(c),
                                     detail::triangleTensor(m, metric, a, b, c))
            .q;
    };
    return std::min(quality(p0, p1, p2), quality(q0, q1, q2));
}

/// Vertex valences of a mesh under flips, counted once per vertex (HalfEdgeMesh::valence) and
/// then kept up to date by flipped(): a sweep asks for the four of every quad it visits. The
/// table is only allocated at the first question (not for the metric Delaunay criterion).
class Valences {
public:
    explicit Valences(const HalfEdgeMesh& m) : m_(m) {}
    int operator()(int v) {
        if (v_.empty()) v_.assign(std::size_t(m_.vertexSlots()), -1);
        int& n = v_[std::size_t(v)];
        if (n < 0) n = m_.valence(v);
        return n;
    }
    /// Edge ab was flipped to cd.
    void flipped(const Quad& q) {
        if (v_.empty()) return;
        for (int v : {q.a, q.b})
            if (v_[std::size_t(v)] >= 0) --v_[std::size_t(v)];
        for (int v : {q.c, q.d})
            if (v_[std::size_t(v)] >= 0) ++v_[std::size_t(v)];
    }

private:
    const HalfEdgeMesh& m_;
    std::vector<int> v_;
};

bool valenceFlipWanted(const HalfEdgeMesh& m, int h, const core::MetricField* metric, const FlipOptions& o,
                       Valences& valence) {
    const Quad q = quadOf(m, h);
    const int va = valence(q.a), vb = valence(q.b), vc = valence(q.c), vd = valence(q.d);
    const int ia = idealValence(m, q.a), ib = idealValence(m, q.b), ic = idealValence(m, q.c),
              id = idealValence(m, q.d);
    auto sq = [](int x) { return x * x; };
    const int before = sq(va - ia) + sq(vb - ib) + sq(vc - ic) + sq(vd - id);
    const int after = sq(va - 1 - ia) + sq(vb - 1 - ib) + sq(vc + 1 - ic) + sq(vd + 1 - id);
    if (after >= before) return false;
    const double oldQ = pairMinQuality(m, q.a, q.b, q.c, q.b, q.a, q.d, metric);
    const double newQ = pairMinQuality(m, q.a, q.d, q.c, q.d, q.b, q.c, metric);
    return newQ >= o.valenceQualityRatio * oldQ;
}

}  // namespace

bool violatesMetricDelaunay(const HalfEdgeMesh& m, int h, const core::MetricField* metric) {
    if (m.twin(h) < 0 || m.isConstrained(h)) return false;
    const Quad q = quadOf(m, h);
    const Point2 &pa = m.position(q.a), &pb = m.position(q.b), &pc = m.position(q.c), &pd = m.position(q.d);
    // the metric of the edge: the mean of its ends' tensors (the metric linear along it, at its midpoint)
    const core::Tensor2 t =
        metric ? (m.vertexMetric(q.a, *metric) + m.vertexMetric(q.b, *metric)) * 0.5 : core::Tensor2::identity();
    // d strictly inside the circumellipse of abc in the metric (beyond the shared tolerance)
    return core::internal::metricInCircle(pa, pb, pc, pd, t).sign() == core::internal::Sign::Positive;
}

int idealValence(const HalfEdgeMesh& m, int v) {
    if (!m.onBoundary(v)) return 6;
    double angle = 0;
    m.forEachOutgoing(v, [&](int h) {
        const Point2 u = m.position(m.target(h)) - m.position(v);
        const Point2 w = m.position(m.target(HalfEdgeMesh::next(h))) - m.position(v);
        angle += std::atan2(u.x() * w.y() - u.y() * w.x(), u.dot(w));
    });
    return std::max(2, int(std::lround(angle * 180 / kPi / 60.0)) + 1);
}

namespace {

/// flipEdges and flipEdgesNear: the first sweep over every edge (around null) or near `around`.
FlipResult flipSweeps(HalfEdgeMesh& m, const core::MetricField* metric, const FlipOptions& o,
                      const std::vector<int>* around, std::vector<int>* changedOut) {
    FlipResult r;
    r.stop = OptimizeStop::MaxIterations;
    // The first sweep visits every edge; later ones only the edges whose quad a flip of the
    // previous sweep changed (the criteria depend on the quad's four vertices alone).
    std::vector<int> touched = around ? *around : std::vector<int>{};
    detail::EdgesNear near;
    Valences valences(m);
    for (int sweep = 0; sweep < o.maxSweeps; ++sweep) {
        std::size_t flips = 0;
        std::vector<int> changed;
        const auto visit = [&](int h) {
            const bool wanted = o.criterion == FlipCriterion::MetricDelaunay
                                    ? violatesMetricDelaunay(m, h, metric)
                                    : valenceFlipWanted(m, h, metric, o, valences);
            if (!wanted || !m.canFlip(h)) return;
            const Quad q = quadOf(m, h);
            if (!m.flip(h)) return;
            valences.flipped(q);
            ++flips;
            changed.insert(changed.end(), {q.a, q.b, q.c, q.d});
        };
        if (sweep == 0 && !around)
            detail::forEachFlippable(m, visit);
        else
            for (int h : near.collect(m, touched))
                if (detail::EdgesNear::stillFlippable(m, h)) visit(h);
        if (changedOut) changedOut->insert(changedOut->end(), changed.begin(), changed.end());
        touched = std::move(changed);
        r.flips += flips;
        r.sweeps = sweep + 1;
        if (flips == 0) {
            r.stop = OptimizeStop::Converged;
            break;
        }
    }
    return r;
}

}  // namespace

FlipResult flipEdges(HalfEdgeMesh& m, const core::MetricField* metric, const FlipOptions& o) {
    return flipSweeps(m, metric, o, nullptr, nullptr);
}

FlipResult flipEdgesNear(HalfEdgeMesh& m, const core::MetricField* metric, const FlipOptions& o,
                         const std::vector<int>& around, std::vector<int>* changed) {
    return flipSweeps(m, metric, o, &around, changed);
}

FlipResult flipEdges(core::TriMesh& mesh, const core::MetricField* metric, const FlipOptions& options) {
    return detail::editInPlace(mesh, options.topology, [&](HalfEdgeMesh& m) { return flipEdges(m, metric, options); });
}

}  // namespace riemesh::refine
