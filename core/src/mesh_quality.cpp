// Mesh quality in a metric: per-triangle figures, integrated edge lengths, valences and their
// distributions; broken triangles are skipped or flagged (see mesh_quality.hpp).

#include "riemesh/core/mesh_quality.hpp"

#include "riemesh/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <numeric>

namespace riemesh::core {

namespace {

double angleDeg(const Point2& u, const Point2& v, const Tensor2& m) {
    const double nu = m.norm(u), nv = m.norm(v);
    if (!(nu > 0) || !(nv > 0)) return 0;
    return std::acos(std::clamp(m.dot(u, v) / (nu * nv), -1.0, 1.0)) * 180.0 / M_PI;
}

/// Percentile p of `values` (linear interpolation between order statistics), in O(n):
/// partially reorders `values`.
double percentile(std::vector<double>& values, double p) {
    if (values.empty()) return 0;
    const double pos = p * double(values.size() - 1);
    const std::size_t i = std::size_t(pos);
    const double f = pos - double(i);
    std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(i), values.end());
    const double lo = values[i];
    if (i + 1 >= values.size() || f == 0) return lo;
    const double hi = *std::min_element(values.begin() + std::ptrdiff_t(i) + 1, values.end());
    return (1 - f) * lo + f * hi;
}

using Triangles = std::vector<std::array<int, 3>>;

/// Calls f(a, b, uses) once per undirected edge of `triangles` (corners in [0, nv)), uses = number
/// of triangles (1 on the boundary, 2 inside; more for a non-manifold edge counts as 2), without
/// hashing: half-edges are bucketed by their origin and each is matched with its reverse.
template <class F>
void forEachEdge(const Triangles& triangles, std::size_t nv, F&& f) {
    std::vector<std::uint32_t> start(nv + 1, 0), targets(triangles.size() * 3);
    for (const auto& t : triangles)
        for (int v : t) ++start[std::size_t(v) + 1];
    for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const auto& t : triangles)
        for (int k = 0; k < 3; ++k) targets[fill[std::size_t(t[k])]++] = std::uint32_t(t[(k + 1) % 3]);
    auto has = [&](std::uint32_t from, std::uint32_t to) {
        for (std::uint32_t i = start[from]; i < start[from + 1]; ++i)
            if (targets[i] == to) return true;
        return false;
    };
    for (std::uint32_t a = 0; a < nv; ++a)
        for (std::uint32_t i = start[a]; i < start[a + 1]; ++i) {
            const std::uint32_t b = targets[i];
            // Skip repeats of the same directed edge (non-manifold input) after the first.
            bool repeat = false;
            for (std::uint32_t j = start[a]; j < i && !repeat; ++j) repeat = targets[j] == b;
            if (repeat) continue;
            const bool reverse = has(b, a);
            if (a < b || !reverse) f(int(a), int(b), reverse ? 2 : 1);
        }
}

/// Corners in range and distinct: the triangle has a shape to measure.
bool measurable(const std::array<int, 3>& t, std::size_t nv) {
    for (int v : t)
        if (v < 0 || std::size_t(v) >= nv) return false;
    return t[0] != t[1] && t[1] != t[2] && t[0] != t[2];
}

/// Figures of every triangle (NaN for unmeasurable ones, q < 0 for clockwise ones); fills
/// `measured` with the measurable triangles when some are skipped (else leaves it empty).
void measureTriangles(const TriMesh& mesh, const MetricField* metric, QualityReport& r, Triangles& measured) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::size_t nv = mesh.vertices.size();
    r.triangles.reserve(mesh.triangles.size());
    for (const auto& tri : mesh.triangles) {
        if (!measurable(tri, nv)) {
            if (r.skippedTriangles++ == 0)
                std::copy_if(mesh.triangles.begin(), mesh.triangles.end(), std::back_inserter(measured),
                             [nv](const auto& t) { return measurable(t, nv); });
            r.triangles.push_back({nan, nan, nan, nan});
            continue;
        }
        const Point2 &a = mesh.vertices[std::size_t(tri[0])], &b = mesh.vertices[std::size_t(tri[1])],
                     &c = mesh.vertices[std::size_t(tri[2])];
        const Tensor2 m = metric ? metric->at((a + b + c) / 3.0) : Tensor2::identity();
        TriangleQuality t = triangleQuality(a, b, c, m);
        if (orient2d(a, b, c) < 0) t.q = -t.q;
        r.triangles.push_back(t);
    }
    r.measuredTriangles = mesh.triangles.size() - r.skippedTriangles;
}

}  // namespace

TriangleQuality triangleQuality(const Point2& a, const Point2& b, const Point2& c, const Tensor2& m) {
    TriangleQuality t;
    const double la = m.norm(c - b), lb = m.norm(a - c), lc = m.norm(b - a);
    const double area = 0.5 * std::abs(orient2d(a, b, c)) * std::sqrt(std::max(m.det(), 0.0));
    const double sum2 = la * la + lb * lb + lc * lc;
    t.q = sum2 > 0 ? std::min(1.0, 4 * std::sqrt(3.0) * area / sum2) : 0;
    const double A = angleDeg(b - a, c - a, m), B = angleDeg(a - b, c - b, m);
    const double C = area > 0 ? 180.0 - A - B : angleDeg(a - c, b - c, m);
    t.minAngleDeg = std::min({A, B, C});
    t.maxAngleDeg = std::max({A, B, C});
    const double lmin = std::min({la, lb, lc});
    t.radiusEdge = area > 0 && lmin > 0 ? la * lb * lc / (4 * area) / lmin : std::numeric_limits<double>::infinity();
    return t;
}

double integratedLength(const MetricField& metric, const Point2& p, const Point2& q, int samples) {
    if (samples < 1) throw InputError("integratedLength: edgeSamples must be >= 1");
    const Point2 step = (q - p) / samples;
    double len = 0;
    for (int k = 0; k < samples; ++k) len += metric.at(p + (k + 0.5) * step).norm(step);
    return len;
}

Distribution distributionOf(std::vector<double> values, int bins, double lo, double hi) {
    Distribution d;
    std::erase_if(values, [](double v) { return !std::isfinite(v); });
    if (values.empty()) return d;
    const auto [mn, mx] = std::minmax_element(values.begin(), values.end());
    d.min = *mn;
    d.max = *mx;
    d.mean = std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
    if (lo == hi) {
        lo = d.min;
        hi = d.max > d.min ? d.max : d.min + 1;
    }
    d.histLo = lo;
    d.histHi = hi;
    d.histogram.assign(std::size_t(std::max(bins, 1)), 0);
    for (double v : values) {
        const double f = (v - lo) / (hi - lo);
        const auto b = std::size_t(std::clamp(f * double(d.histogram.size()), 0.0, double(d.histogram.size() - 1)));
        ++d.histogram[b];
    }
    d.p05 = percentile(values, 0.05);
    d.p50 = percentile(values, 0.5);
    d.p95 = percentile(values, 0.95);
    return d;
}

QualityReport measureQuality(const TriMesh& mesh, const MetricField* metric, const QualityOptions& o) {
    QualityReport r;
    r.vertices = mesh.vertices.size();
    r.triangleCount = mesh.triangles.size();
    Triangles measured;
    measureTriangles(mesh, metric, r, measured);
    std::vector<int> valence(mesh.vertices.size(), 0);
    std::vector<char> onBoundary(mesh.vertices.size(), 0);
    r.edgeLengths.reserve(mesh.triangles.size() * 3 / 2 + 16);
    std::size_t near = 0;
    forEachEdge(r.skippedTriangles ? measured : mesh.triangles, mesh.vertices.size(), [&](int a, int b, int uses) {
        ++valence[std::size_t(a)];
        ++valence[std::size_t(b)];
        if (uses == 1) onBoundary[std::size_t(a)] = onBoundary[std::size_t(b)] = 1;
        const Point2 &p = mesh.vertices[std::size_t(a)], &q = mesh.vertices[std::size_t(b)];
        const double len = metric ? integratedLength(*metric, p, q, o.edgeSamples) : (q - p).norm();
        r.edgeLengths.push_back(len);
        if (len >= o.targetLength / std::sqrt(2.0) && len <= o.targetLength * std::sqrt(2.0)) ++near;
    });
    r.edges = r.edgeLengths.size();
    r.shareEdgesNearTarget = r.edges ? double(near) / double(r.edges) : 0;
    std::vector<double> q, amin, amax, re, val;
    for (auto* v : {&q, &amin, &amax, &re}) v->reserve(r.triangles.size());
    for (const auto& t : r.triangles) {
        q.push_back(t.q);
        amin.push_back(t.minAngleDeg);
        amax.push_back(t.maxAngleDeg);
        re.push_back(t.radiusEdge);
    }
    for (std::size_t v = 0; v < valence.size(); ++v)
        if (valence[v] > 0 && !onBoundary[v]) val.push_back(valence[v]);
    r.interiorVertices = val.size();
    const int bins = o.histogramBins;
    r.q = distributionOf(q, bins, 0, 1);
    r.minAngleDeg = distributionOf(amin, bins, 0, 60);
    r.maxAngleDeg = distributionOf(amax, bins, 60, 180);
    r.radiusEdge = distributionOf(re, bins);
    r.edgeLength = distributionOf(r.edgeLengths, bins);
    r.valence = distributionOf(val, 12, 0.5, 12.5);
    return r;
}

}  // namespace riemesh::core
