#include "riemesh/core/mesh_quality.hpp"

#include "riemesh/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <unordered_map>

namespace riemesh::core {

namespace {

double angleDeg(const Point2& u, const Point2& v, const Tensor2& m) {
    const double nu = m.norm(u), nv = m.norm(v);
    if (!(nu > 0) || !(nv > 0)) return 0;
    return std::acos(std::clamp(m.dot(u, v) / (nu * nv), -1.0, 1.0)) * 180.0 / M_PI;
}

double percentile(const std::vector<double>& sorted, double p) {
    if (sorted.empty()) return 0;
    const double pos = p * double(sorted.size() - 1);
    const std::size_t i = std::size_t(pos);
    const double f = pos - double(i);
    return i + 1 < sorted.size() ? (1 - f) * sorted[i] + f * sorted[i + 1] : sorted[i];
}

std::uint64_t edgeKey(int a, int b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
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
    std::sort(values.begin(), values.end());
    d.min = values.front();
    d.max = values.back();
    d.mean = std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
    d.p05 = percentile(values, 0.05);
    d.p50 = percentile(values, 0.5);
    d.p95 = percentile(values, 0.95);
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
    return d;
}

QualityReport measureQuality(const TriMesh& mesh, const MetricField* metric, const QualityOptions& o) {
    QualityReport r;
    r.vertices = mesh.vertices.size();
    r.triangleCount = mesh.triangles.size();
    r.triangles.reserve(mesh.triangles.size());
    // Undirected edges, counted by the triangles that use them (1 = boundary edge).
    std::unordered_map<std::uint64_t, int> edgeUse;
    edgeUse.reserve(mesh.triangles.size() * 2);
    for (const auto& tri : mesh.triangles) {
        const Point2 &a = mesh.vertices[std::size_t(tri[0])], &b = mesh.vertices[std::size_t(tri[1])],
                     &c = mesh.vertices[std::size_t(tri[2])];
        const Tensor2 m = metric ? metric->at((a + b + c) / 3.0) : Tensor2::identity();
        r.triangles.push_back(triangleQuality(a, b, c, m));
        for (int k = 0; k < 3; ++k) ++edgeUse[edgeKey(tri[k], tri[(k + 1) % 3])];
    }
    std::vector<int> valence(mesh.vertices.size(), 0);
    std::vector<char> onBoundary(mesh.vertices.size(), 0);
    r.edgeLengths.reserve(edgeUse.size());
    std::size_t near = 0;
    for (const auto& [key, uses] : edgeUse) {
        const int a = int(key >> 32), b = int(key & 0xffffffffu);
        ++valence[std::size_t(a)];
        ++valence[std::size_t(b)];
        if (uses == 1) onBoundary[std::size_t(a)] = onBoundary[std::size_t(b)] = 1;
        const Point2 &p = mesh.vertices[std::size_t(a)], &q = mesh.vertices[std::size_t(b)];
        const double len = metric ? integratedLength(*metric, p, q, o.edgeSamples) : (q - p).norm();
        r.edgeLengths.push_back(len);
        if (len >= o.targetLength / std::sqrt(2.0) && len <= o.targetLength * std::sqrt(2.0)) ++near;
    }
    r.edges = edgeUse.size();
    r.shareEdgesNearTarget = r.edges ? double(near) / double(r.edges) : 0;
    std::vector<double> q, amin, amax, re, val;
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
