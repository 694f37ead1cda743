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

/// Tries to collapse a into b; returns true when done. Between two curve vertices the kept vertex
/// slides to the middle of the curve piece ab (it does not leave its interior neighbours' edges
/// stretched across the whole piece); elsewhere it goes where HalfEdgeMesh::collapsePoint puts it.
bool tryCollapse(HalfEdgeMesh& m, const core::MetricField* metric, int a, int b, double high, int samples,
                 bool guardKeptPlace) {
    if (!m.collapseAllowed(a, b)) return false;
    Point2 q = m.collapsePoint(a, b, 0.5 * (m.position(a) + m.position(b)));
    double slide = 0;
    if (m.kind(a) == VertexKind::Curve && m.kind(b) == VertexKind::Curve) {
        const HalfEdgeMesh::CurveNeighbours n = m.curveNeighbours(b);
        if (n.first == a || n.second == a) {
            slide = 0.5 * (n.first == a ? n.dsFirst : n.dsSecond);
            q = m.curves()[std::size_t(n.curve)].at(n.s + slide);
        }
    }
    // With guardKeptPlace, a slid collapse must also hold with the kept vertex where it was:
    // relaxation along the curve may take it back there, and an edge then over `high` would be
    // split again in the next round (a split-collapse cycle).
    if (guardKeptPlace && slide != 0 && !starStaysValid(m, metric, a, b, m.position(b), high, samples)) return false;
    if (!starStaysValid(m, metric, a, b, q, high, samples)) return false;
    if (q != m.position(b) && !starStaysValid(m, metric, b, a, q, high, samples)) return false;
    if (!m.collapse(a, b, q)) return false;
    if (slide != 0) m.slideOnCurve(b, slide);
    return true;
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

namespace {

/// collapseShortEdges; guardKeptPlace as in tryCollapse.
std::size_t collapsePasses(HalfEdgeMesh& m, const core::MetricField* metric, double low, double high, int samples,
                           std::vector<int>* changedOut, bool guardKeptPlace) {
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
            // Between two interior vertices both directions test the same stars at the same
            // midpoint: a refused collapse is not tried the other way.
            const bool interior = m.kind(e.a) == VertexKind::Interior && m.kind(e.b) == VertexKind::Interior;
            if (tryCollapse(m, metric, e.a, e.b, high, samples, guardKeptPlace))
                kept = e.b;
            else if (!interior && tryCollapse(m, metric, e.b, e.a, high, samples, guardKeptPlace))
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

}  // namespace

std::size_t collapseShortEdges(HalfEdgeMesh& m, const core::MetricField* metric, double low, double high, int samples,
                               std::vector<int>* changed) {
    return collapsePasses(m, metric, low, high, samples, changed, true);
}

namespace {

/// What relax did: its flips and the ODT energy of the whole mesh after it (-1 when it did not run).
struct Relaxed {
    std::size_t flips = 0;
    double energy = -1;
};

/// `sweeps` metric ODT sweeps (none when 0) over the whole mesh, or, when `start` is given,
/// starting from the vertices it lists; after the first sweep, the Smoother's active set
/// (SmoothingOptions::activeMove).
Relaxed relax(HalfEdgeMesh& m, const core::MetricField* metric, int sweeps, const std::vector<int>* start) {
    if (sweeps <= 0) return {};
    SmoothingOptions s;
    s.maxIterations = sweeps;
    s.relativeTolerance = 0;
    Smoother sm(m, metric, s);
    if (start) sm.init(*start);
    const SmoothingResult& r = sm.run();
    return {r.flips, r.energies.back()};
}

/// Worst metric quality (4 sqrt 3 |T|_M / sum |e|^2_M, a triangle's metric the mean of its
/// corners' tensors) of v's star with v at q; 0 when a triangle would not be positive.
double starQuality(const HalfEdgeMesh& m, const core::MetricField* metric, int v, const Point2& q) {
    const core::Tensor2 mq = detail::metricAt(metric, q);
    double worst = 1;
    m.forEachOutgoing(v, [&](int h) {
        const int b = m.target(h), c = m.target(HalfEdgeMesh::next(h));
        const Point2 &pb = m.position(b), &pc = m.position(c);
        if (!positiveTriangle(q, pb, pc)) {
            worst = 0;
            return;
        }
        const core::Tensor2 t =
            detail::meanTensor(mq, detail::vertexTensor(m, metric, b), detail::vertexTensor(m, metric, c));
        worst = std::min(worst, detail::metricQuality(q, pb, pc, t));
    });
    return worst;
}

/// How many of v's edges, with v at q, have a metric length outside [lo, hi].
int edgesOutside(const HalfEdgeMesh& m, const core::MetricField* metric, int v, const Point2& q, double lo, double hi,
                 int samples) {
    int n = 0;
    for (int x : m.neighbourVertices(v)) {
        const double len = metricLength(metric, q, m.position(x), samples);
        n += len < lo || len > hi;
    }
    return n;
}

/// Moves end v of edge uv, whose metric length `len` is outside the band [lo, hi], towards the
/// place where the edge would be `target` long: an interior v along the edge, a curve v along its
/// curve when u is its curve neighbour (corners and other curve vertices stay). Halves the move
/// until fewer of v's edges are outside the band and its star's worst quality stays at least
/// min(before, floor); returns true when v moved.
bool relocate(HalfEdgeMesh& m, const core::MetricField* metric, int v, int u, double len, double target, double lo,
              double hi, double floor, int samples) {
    const Point2 p = m.position(v), pu = m.position(u);
    double slide = 0;
    HalfEdgeMesh::CurveNeighbours n;
    if (m.kind(v) == VertexKind::Corner) return false;
    if (m.kind(v) == VertexKind::Curve) {
        n = m.curveNeighbours(v);
        if (n.first != u && n.second != u) return false;
        const double toU = n.first == u ? n.dsFirst : n.dsSecond, toOther = n.first == u ? n.dsSecond : n.dsFirst;
        slide = toU * (1 - target / len);  // away from u when short, towards it when long
        if (slide * toOther > 0) slide = std::copysign(std::min(std::abs(slide), 0.5 * std::abs(toOther)), slide);
    }
    const double before = starQuality(m, metric, v, p), need = std::min(before, floor);
    const int outside = edgesOutside(m, metric, v, p, lo, hi, samples);
    for (double lambda = 1; lambda > 0.1; lambda *= 0.5) {
        const Point2 q = m.kind(v) == VertexKind::Curve ? m.curves()[std::size_t(n.curve)].at(n.s + lambda * slide)
                                                        : Point2(p + lambda * (target / len - 1) * (p - pu));
        if (edgesOutside(m, metric, v, q, lo, hi, samples) >= outside || starQuality(m, metric, v, q) < need) continue;
        if (m.kind(v) == VertexKind::Curve)
            m.slideOnCurve(v, lambda * slide);
        else
            m.setPosition(v, q);
        return true;
    }
    return false;
}

/// The pass after the last round. The rounds' ratios (4/5, 4/3) keep a margin inside the band
/// [L / sqrt 2, L sqrt 2] the unit-edge share counts; the edges still outside it are mostly short
/// ones whose collapse would make an edge longer than 4/3 L. Collapses them as long as no edge
/// leaves the band, splits the long ones, flips and relaxes around what changed, then moves an end
/// of each edge still outside (relocate).
void bandPass(HalfEdgeMesh& m, const core::MetricField* metric, const RemeshOptions& o, RemeshRound& r) {
    const double lo = o.targetLength / std::sqrt(2.0), hi = o.targetLength * std::sqrt(2.0);
    std::vector<int> around;
    r.collapses += collapsePasses(m, metric, lo, hi, o.edgeSamples, &around, false);  // no round follows
    r.splits += splitLongEdges(m, metric, hi, o.edgeSamples, &around);
    if (!around.empty()) {
        std::vector<int> changed = around;
        r.flips += flipEdgesNear(m, metric, FlipOptions{}, around, &changed).flips;
        r.flips += relax(m, metric, o.smoothingIterations, &changed).flips;
    }
    const auto outside = [&](bool longer) { return edgesBy(m, metric, o.edgeSamples, longer, longer ? hi : lo); };
    for (const bool longer : {false, true})
        for (const EdgeLen& e : outside(longer)) {
            const int h = edgeOf(m, e.a, e.b);
            if (h < 0) continue;
            const double len = edgeLength(m, metric, h, o.edgeSamples);
            if (len >= lo && len <= hi) continue;
            if (!relocate(m, metric, e.b, e.a, len, o.targetLength, lo, hi, o.relocateQuality, o.edgeSamples))
                relocate(m, metric, e.a, e.b, len, o.targetLength, lo, hi, o.relocateQuality, o.edgeSamples);
        }
}

}  // namespace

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
    const Relaxed relaxed = relax(mesh_, metric_, o.smoothingIterations, local ? &changed : nullptr);
    r.flips += relaxed.flips;
    const bool converged = r.splits == 0 && r.collapses == 0;
    ++result_.iterations;
    const bool band = o.bandPass && (converged || result_.iterations >= o.maxIterations);
    if (band) bandPass(mesh_, metric_, o, r);
    const std::vector<double> lengths = metricEdgeLengths(mesh_, metric_, o.edgeSamples);
    const double lo = o.targetLength / std::sqrt(2.0), hi = o.targetLength * std::sqrt(2.0);
    const auto near = std::count_if(lengths.begin(), lengths.end(), [&](double l) { return l >= lo && l <= hi; });
    r.shareNearTarget = lengths.empty() ? 0 : double(near) / double(lengths.size());
    r.triangles = mesh_.liveTriangles();
    // The relaxation's energy (measured at its start, then changed move by move and flip by flip)
    // unless the band pass changed the mesh after it.
    r.energy = !band && relaxed.energy >= 0 ? relaxed.energy : smoothingEnergy(mesh_, metric_, SmoothingMethod::Odt);
    result_.rounds.push_back(r);
    if (converged) {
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
