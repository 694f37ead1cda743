#include "riemesh/refine/remeshing.hpp"

#include "optimize_detail.hpp"
#include "riemesh/core/error.hpp"
#include "riemesh/refine/edge_flips.hpp"

#include <algorithm>
#include <stdexcept>
#include <cmath>
#include <tuple>
#include <utility>

namespace riemesh::refine {

using detail::metricLength;
using detail::positiveTriangle;

namespace {

/// Metric length of the edge of h (cached in the mesh; Euclidean without a metric).
double edgeLength(const HalfEdgeMesh& m, const core::MetricField* metric, int h, int samples) {
    return metric ? m.edgeLength(h, *metric, samples) : (m.position(m.target(h)) - m.position(m.origin(h))).norm();
}

struct EdgeLen {
    double len;
    int a, b;
};

/// Every undirected edge once (the half-edge with the larger twin, or the boundary one).
template <class F>
void forEachEdge(const HalfEdgeMesh& m, F&& f) {
    for (int h = 0; h < 3 * m.triangleSlots(); ++h) {
        if (!m.triangleAlive(h / 3)) continue;
        const int g = m.twin(h);
        if (g < 0 || h < g) f(h);
    }
}

/// The edges longer (or shorter) than limit, longest (shortest) first: every edge when
/// `around` is null, else only the edges at the vertices it lists (the only ones an edit of
/// the previous pass changed: local work).
std::vector<EdgeLen> edgesBy(const HalfEdgeMesh& m, const core::MetricField* metric, int samples, bool longer,
                             double limit, const std::vector<int>* around = nullptr) {
    std::vector<EdgeLen> out;
    const auto consider = [&](int h) {
        const double len = edgeLength(m, metric, h, samples);
        const int a = m.origin(h), b = m.target(h);
        if (longer ? len > limit : len < limit) out.push_back({len, std::min(a, b), std::max(a, b)});
    };
    if (!around) {
        forEachEdge(m, consider);
    } else {
        for (int v : *around)
            if (m.vertexAlive(v)) {
                int last = -1;
                m.forEachOutgoing(v, [&](int h) { consider(last = h); });
                if (m.onBoundary(v)) consider(HalfEdgeMesh::prev(last));  // the boundary edge into v
            }
    }
    std::sort(out.begin(), out.end(), [longer](const EdgeLen& x, const EdgeLen& y) {
        if (x.len != y.len) return longer ? x.len > y.len : x.len < y.len;
        return std::pair(x.a, x.b) < std::pair(y.a, y.b);
    });
    // An edge between two listed vertices came twice (the same length: the same order of ends).
    out.erase(std::unique(out.begin(), out.end(),
                          [](const EdgeLen& x, const EdgeLen& y) { return x.a == y.a && x.b == y.b; }),
              out.end());
    return out;
}

/// The half-edge of edge ab in either direction, -1 when gone.
int edgeOf(const HalfEdgeMesh& m, int a, int b) {
    const int h = m.findHalfEdge(a, b);
    return h >= 0 ? h : m.findHalfEdge(b, a);
}

/// True when every triangle around `v` that does not contain `skip`, with v moved to q, is
/// positive and every edge from q to v's neighbours (other than skip) is at most `high` long.
bool starStaysValid(const HalfEdgeMesh& m, const core::MetricField* metric, int v, int skip, const Point2& q,
                    double high, int samples) {
    bool ok = true;
    m.forEachOutgoing(v, [&](int h) {
        const int b = m.target(h), c = m.target(HalfEdgeMesh::next(h));
        if (!ok || b == skip || c == skip) return;
        if (!positiveTriangle(q, m.position(b), m.position(c))) ok = false;
    });
    if (!ok) return false;
    for (int x : m.neighbourVertices(v))
        if (x != skip && metricLength(metric, q, m.position(x), samples) > high) return false;
    return true;
}

/// Tries to collapse a into b; returns true when done.
bool tryCollapse(HalfEdgeMesh& m, const core::MetricField* metric, int a, int b, double high, int samples) {
    if (!m.collapseAllowed(a, b)) return false;
    const Point2 q = m.collapsePoint(a, b, 0.5 * (m.position(a) + m.position(b)));
    if (!starStaysValid(m, metric, a, b, q, high, samples)) return false;
    if (q != m.position(b) && !starStaysValid(m, metric, b, a, q, high, samples)) return false;
    return m.collapse(a, b, q);
}

}  // namespace

std::vector<double> metricEdgeLengths(const HalfEdgeMesh& m, const core::MetricField* metric, int samples) {
    std::vector<double> out;
    forEachEdge(m, [&](int h) { out.push_back(edgeLength(m, metric, h, samples)); });
    return out;
}

std::size_t splitLongEdges(HalfEdgeMesh& m, const core::MetricField* metric, double limit, int samples,
                           std::vector<int>* changed) {
    std::size_t splits = 0;
    std::vector<int> added;  // the vertices the previous pass inserted
    for (int pass = 0; pass < 16; ++pass) {
        std::size_t now = 0;
        const std::vector<EdgeLen> todo = edgesBy(m, metric, samples, true, limit, pass > 0 ? &added : nullptr);
        added.clear();
        for (const EdgeLen& e : todo) {
            const int h = edgeOf(m, e.a, e.b);
            if (h < 0) continue;
            const int a = m.origin(h), b = m.target(h), g = m.twin(h);
            const Point2 q = m.splitPoint(h, detail::metricMidpoint(metric, m.position(a), m.position(b), samples));
            const int c = m.origin(HalfEdgeMesh::prev(h));
            bool ok =
                positiveTriangle(m.position(a), q, m.position(c)) && positiveTriangle(q, m.position(b), m.position(c));
            if (g >= 0) {
                const int d = m.origin(HalfEdgeMesh::prev(g));
                ok = ok && positiveTriangle(m.position(b), q, m.position(d)) &&
                     positiveTriangle(q, m.position(a), m.position(d));
            }
            if (!ok) continue;
            added.push_back(m.split(h, q));
            if (changed) {
                changed->insert(changed->end(), {added.back(), a, b, c});
                if (g >= 0) changed->push_back(m.origin(HalfEdgeMesh::prev(g)));
            }
            ++now;
        }
        splits += now;
        if (now == 0) break;
    }
    return splits;
}

std::size_t collapseShortEdges(HalfEdgeMesh& m, const core::MetricField* metric, double low, double high, int samples,
                               std::vector<int>* changedOut) {
    std::size_t collapses = 0;
    std::vector<int> changed;  // the kept vertices of the previous pass's collapses and their neighbours
    for (int pass = 0; pass < 16; ++pass) {
        std::size_t now = 0;
        const std::vector<EdgeLen> todo = edgesBy(m, metric, samples, false, low, pass > 0 ? &changed : nullptr);
        changed.clear();
        for (const EdgeLen& e : todo) {
            if (!m.vertexAlive(e.a) || !m.vertexAlive(e.b)) continue;
            const int h = edgeOf(m, e.a, e.b);
            if (h < 0 || edgeLength(m, metric, h, samples) >= low) continue;
            int kept = -1;
            if (tryCollapse(m, metric, e.a, e.b, high, samples))
                kept = e.b;
            else if (tryCollapse(m, metric, e.b, e.a, high, samples))
                kept = e.a;
            if (kept < 0) continue;
            ++now;
            changed.push_back(kept);
            for (int x : m.neighbourVertices(kept)) changed.push_back(x);
        }
        collapses += now;
        if (changedOut) changedOut->insert(changedOut->end(), changed.begin(), changed.end());
        if (now == 0) break;
    }
    return collapses;
}

// ---------------------------------------------------------------- Remesher

Remesher::Remesher(HalfEdgeMesh& mesh, const core::MetricField* metric, const RemeshOptions& options)
    : mesh_(mesh), metric_(metric), options_(options) {}

void Remesher::init() {
    const RemeshOptions& o = options_;
    if (!(o.targetLength > 0) || !std::isfinite(o.targetLength))
        throw core::InputError("remesh: target length must be positive and finite, got " +
                               std::to_string(o.targetLength));
    if (!(o.collapseRatio > 0) || !(o.splitRatio > o.collapseRatio))
        throw core::InputError("remesh: need 0 < collapse ratio < split ratio, got " + std::to_string(o.collapseRatio) +
                               " and " + std::to_string(o.splitRatio));
    if (o.edgeSamples < 1) throw core::InputError("remesh: edge samples must be >= 1");
    result_ = {};
    initialised_ = true;
    done_ = o.maxIterations <= 0;
}

bool Remesher::step() {
    if (!initialised_) throw std::logic_error("Remesher::step() before init()");
    if (done_) return false;
    const RemeshOptions& o = options_;
    const double high = o.splitRatio * o.targetLength, low = o.collapseRatio * o.targetLength;
    RemeshRound r;
    // After the first round, flips and relaxation work only around what this round's splits and
    // collapses (and the flips they set off) changed: the rest was flipped and relaxed before.
    const bool local = o.localRounds && result_.iterations > 0;
    std::vector<int> changed;
    r.splits = splitLongEdges(mesh_, metric_, high, o.edgeSamples, &changed);
    r.collapses = collapseShortEdges(mesh_, metric_, low, high, o.edgeSamples, &changed);
    const auto flip = [&](const FlipOptions& f) {
        if (!local) return flipEdges(mesh_, metric_, f).flips;
        const std::vector<int> around = changed;
        return flipEdgesNear(mesh_, metric_, f, around, &changed).flips;
    };
    if (o.valenceFlips) {
        FlipOptions f;
        f.criterion = FlipCriterion::Valence;
        f.maxSweeps = 3;
        r.flips += flip(f);
    }
    r.flips += flip(FlipOptions{});
    if (o.smoothingIterations > 0) {
        SmoothingOptions s;
        s.maxIterations = o.smoothingIterations;
        s.relativeTolerance = 0;
        Smoother sm(mesh_, metric_, s);
        if (local) sm.init(changed);
        r.flips += sm.run().flips;
    }
    const std::vector<double> lengths = metricEdgeLengths(mesh_, metric_, o.edgeSamples);
    const double lo = o.targetLength / std::sqrt(2.0), hi = o.targetLength * std::sqrt(2.0);
    const auto near = std::count_if(lengths.begin(), lengths.end(), [&](double l) { return l >= lo && l <= hi; });
    r.shareNearTarget = lengths.empty() ? 0 : double(near) / double(lengths.size());
    r.triangles = mesh_.liveTriangles();
    r.energy = smoothingEnergy(mesh_, metric_, SmoothingMethod::Odt);
    result_.rounds.push_back(r);
    ++result_.iterations;
    if (r.splits == 0 && r.collapses == 0) {
        result_.stop = OptimizeStop::Converged;
        done_ = true;
    } else if (result_.iterations >= o.maxIterations) {
        result_.stop = OptimizeStop::MaxIterations;
        done_ = true;
    }
    return true;
}

const RemeshResult& Remesher::run() {
    if (!initialised_) init();
    while (step()) {}
    return result_;
}

RemeshResult remesh(core::TriMesh& mesh, const core::MetricField* metric, const RemeshOptions& options) {
    return detail::editInPlace(mesh, options.topology,
                               [&](HalfEdgeMesh& m) { return Remesher(m, metric, options).run(); });
}

}  // namespace riemesh::refine
