#include "riemesh/refine/mesh_topology.hpp"

#include "riemesh/core/mesh_quality.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/core/internal/predicates.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace riemesh::refine {

namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

// ---------------------------------------------------------------- ConstraintCurve

Point2 ConstraintCurve::at(double s) const {
    const std::size_t n = points.size();
    if (n == 0) return {0, 0};
    if (n == 1) return points[0];
    if (closed) {
        s = std::fmod(s, totalLength);
        if (s < 0) s += totalLength;
    } else {
        s = std::clamp(s, 0.0, totalLength);
    }
    // Segment i runs from points[i] (arc[i]) to points[(i + 1) % n].
    std::size_t i = std::size_t(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
    i = i == 0 ? 0 : i - 1;
    if (!closed && i + 1 >= n) i = n - 2;
    const double a0 = arc[i], a1 = i + 1 < n ? arc[i + 1] : totalLength;
    const Point2& p0 = points[i];
    const Point2& p1 = points[(i + 1) % n];
    const double t = a1 > a0 ? (s - a0) / (a1 - a0) : 0;
    return p0 + std::clamp(t, 0.0, 1.0) * (p1 - p0);
}

Point2 ConstraintCurve::tangent(double s) const {
    const double h = 1e-9 * std::max(totalLength, 1e-300);
    Point2 d = at(s + h) - at(s - h);
    if (!closed && (s <= 0 || s >= totalLength)) d = at(std::min(s + h, totalLength)) - at(std::max(s - h, 0.0));
    const double n = d.norm();
    return n > 0 ? Point2(d / n) : Point2(1, 0);
}

// ---------------------------------------------------------------- construction

std::uint64_t HalfEdgeMesh::key(int a, int b) { return core::internal::undirectedEdgeKey(a, b); }

HalfEdgeMesh::HalfEdgeMesh(const core::TriMesh& mesh, const TopologyOptions& options)
    : pos_(mesh.vertices),
      tri_(mesh.triangles),
      attributeCount_(mesh.attributeCount),
      attributes_(mesh.attributes),
      vertexMarkers_(mesh.vertexMarkers) {
    // Fast checks first; on any problem core::validateMesh produces the standard message.
    if (!quickCheck(mesh) || !buildTwins()) {
        core::validateMesh(mesh, "mesh", true);
        throw core::InputError("mesh: invalid mesh: an edge is used twice in the same direction");
    }
    buildConstraints(mesh, options);
    classifyVertices(options);
    buildCurves();
}

bool HalfEdgeMesh::quickCheck(const core::TriMesh& m) {
    const int n = int(m.vertices.size());
    for (const auto& t : m.triangles) {
        if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= n || t[1] >= n || t[2] >= n) return false;
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return false;
        if (!(core::orient2d(m.vertices[std::size_t(t[0])], m.vertices[std::size_t(t[1])],
                             m.vertices[std::size_t(t[2])]) > 0))
            return false;
    }
    for (const auto& e : m.edges)
        if (e.a < 0 || e.b < 0 || e.a >= n || e.b >= n || e.a == e.b) return false;
    return m.attributeCount >= 0 && m.attributes.size() == m.vertices.size() * std::size_t(m.attributeCount) &&
           (m.vertexMarkers.empty() || m.vertexMarkers.size() == m.vertices.size());
}

bool HalfEdgeMesh::buildTwins() {
    const std::size_t nv = pos_.size(), nh = tri_.size() * 3;
    // Outgoing half-edges of every vertex, bucketed by origin (counting sort).
    std::vector<int> start(nv + 1, 0), bucket(nh);
    for (const auto& t : tri_)
        for (int v : t) ++start[std::size_t(v) + 1];
    for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t h = 0; h < nh; ++h) bucket[std::size_t(fill[std::size_t(origin(int(h)))]++)] = int(h);
    twin_.assign(nh, -1);
    for (std::size_t h = 0; h < nh; ++h) {
        const int a = origin(int(h)), b = target(int(h));
        for (int i = start[std::size_t(b)]; i < start[std::size_t(b) + 1]; ++i)
            if (target(bucket[std::size_t(i)]) == a) {
                if (twin_[h] >= 0) return false;  // edge b -> a twice: non-manifold
                twin_[h] = bucket[std::size_t(i)];
            }
    }
    out_.assign(nv, -1);
    kind_.assign(nv, VertexKind::Interior);
    for (std::size_t v = 0; v < nv; ++v) {
        const int b = start[v], e = start[v + 1];
        if (b == e) continue;
        refreshHandle(int(v), bucket[std::size_t(b)]);
        int fan = 0;
        forEachOutgoing(int(v), [&fan](int) { ++fan; });
        if (fan != e - b)
            throw core::InputError("mesh: vertex " + std::to_string(v) + " is non-manifold: its " +
                                   std::to_string(e - b) + " triangles form more than one fan");
    }
    return true;
}

void HalfEdgeMesh::buildConstraints(const core::TriMesh& mesh, const TopologyOptions&) {
    for (std::size_t i = 0; i < mesh.edges.size(); ++i) {
        const core::ConstrainedEdge& e = mesh.edges[i];
        if (findHalfEdge(e.a, e.b) < 0 && findHalfEdge(e.b, e.a) < 0)
            throw core::InputError("mesh: constrained edge " + std::to_string(i) + " (" + std::to_string(e.a) + ", " +
                                   std::to_string(e.b) + ") is not an edge of any triangle");
        ConstraintInfo& c = constraints_[key(e.a, e.b)];
        c.marker = e.marker;
        c.listed = true;
    }
    for (std::size_t h = 0; h < twin_.size(); ++h)
        if (twin_[h] < 0) constraints_.try_emplace(key(origin(int(h)), target(int(h))));
    for (const auto& [k, c] : constraints_) {
        kind_[std::size_t(k >> 32)] = VertexKind::Curve;
        kind_[std::size_t(k & 0xffffffffu)] = VertexKind::Curve;
    }
}

void HalfEdgeMesh::classifyVertices(const TopologyOptions& options) {
    const double cosLimit = std::cos(options.cornerAngleDeg * kPi / 180.0);
    for (int v = 0; v < vertexSlots(); ++v) {
        if (kind_[std::size_t(v)] == VertexKind::Interior || !vertexAlive(v)) continue;
        std::vector<int> ends;
        std::vector<int> markers;
        for (int w : neighbourVertices(v))
            if (const ConstraintInfo* c = constraint(v, w)) {
                ends.push_back(w);
                markers.push_back(c->marker);
            }
        bool corner = ends.size() != 2 || markers[0] != markers[1];
        if (!corner) {
            const Point2 in = pos_[std::size_t(v)] - pos_[std::size_t(ends[0])];
            const Point2 outDir = pos_[std::size_t(ends[1])] - pos_[std::size_t(v)];
            corner = in.dot(outDir) < cosLimit * in.norm() * outDir.norm();
        }
        kind_[std::size_t(v)] = corner ? VertexKind::Corner : VertexKind::Curve;
    }
    // Listed vertices are corners whatever their kind (an interior one: a free point of a domain).
    for (int v : options.fixedVertices)
        if (v >= 0 && v < vertexSlots() && vertexAlive(v)) kind_[std::size_t(v)] = VertexKind::Corner;
}

void HalfEdgeMesh::buildCurves() {
    auto otherEnd = [&](int v, int from) {
        for (int w : neighbourVertices(v))
            if (w != from && constraint(v, w)) return w;
        return -1;
    };
    // Walks from `first` through `second` until a corner (or back to `first`), recording the curve.
    auto walk = [&](int first, int second) {
        const int id = int(curves_.size());
        ConstraintCurve c;
        c.points.push_back(pos_[std::size_t(first)]);
        c.arc.push_back(0);
        int prevV = first, cur = second;
        double s = 0;
        while (true) {
            const double s1 = s + (pos_[std::size_t(cur)] - pos_[std::size_t(prevV)]).norm();
            ConstraintInfo& info = constraints_[key(prevV, cur)];
            info.curve = id;
            info.sLow = prevV < cur ? s : s1;
            info.sHigh = prevV < cur ? s1 : s;
            s = s1;
            if (cur == first || kind_[std::size_t(cur)] == VertexKind::Corner) break;
            c.points.push_back(pos_[std::size_t(cur)]);
            c.arc.push_back(s);
            const int nextV = otherEnd(cur, prevV);
            prevV = cur;
            cur = nextV;
        }
        c.closed = cur == first && kind_[std::size_t(first)] != VertexKind::Corner;
        if (!c.closed) {
            c.points.push_back(pos_[std::size_t(cur)]);
            c.arc.push_back(s);
        }
        c.totalLength = s;
        curves_.push_back(std::move(c));
    };
    for (int v = 0; v < vertexSlots(); ++v) {
        if (kind_[std::size_t(v)] != VertexKind::Corner) continue;
        for (int w : neighbourVertices(v))
            if (const ConstraintInfo* c = constraint(v, w); c && c->curve < 0) walk(v, w);
    }
    for (int v = 0; v < vertexSlots(); ++v) {
        if (kind_[std::size_t(v)] != VertexKind::Curve) continue;
        for (int w : neighbourVertices(v))
            if (const ConstraintInfo* c = constraint(v, w); c && c->curve < 0) walk(v, w);
    }
}

// ---------------------------------------------------------------- queries

double HalfEdgeMesh::doubleArea(int t) const {
    const auto& x = tri_[std::size_t(t)];
    return core::orient2d(pos_[std::size_t(x[0])], pos_[std::size_t(x[1])], pos_[std::size_t(x[2])]);
}

int HalfEdgeMesh::valence(int v) const {
    int n = 0;
    forEachOutgoing(v, [&n](int) { ++n; });
    return n + (onBoundary(v) ? 1 : 0);
}

int HalfEdgeMesh::findHalfEdge(int a, int b) const {
    if (!vertexAlive(a)) return -1;
    int found = -1;
    forEachOutgoing(a, [&](int h) {
        if (target(h) == b) found = h;
    });
    return found;
}

bool HalfEdgeMesh::isConstrained(int h) const {
    if (twin_[std::size_t(h)] < 0) return true;
    const int a = origin(h), b = target(h);
    if (kind_[std::size_t(a)] == VertexKind::Interior || kind_[std::size_t(b)] == VertexKind::Interior) return false;
    return constraints_.count(key(a, b)) > 0;
}

const ConstraintInfo* HalfEdgeMesh::constraint(int a, int b) const {
    if (kind_[std::size_t(a)] == VertexKind::Interior || kind_[std::size_t(b)] == VertexKind::Interior) return nullptr;
    const auto it = constraints_.find(key(a, b));
    return it == constraints_.end() ? nullptr : &it->second;
}

HalfEdgeMesh::CurveNeighbours HalfEdgeMesh::curveNeighbours(int v) const {
    CurveNeighbours r;
    for (int w : neighbourVertices(v)) {
        const ConstraintInfo* c = constraint(v, w);
        if (!c) continue;
        const double sv = v < w ? c->sLow : c->sHigh, sw = v < w ? c->sHigh : c->sLow;
        if (r.first < 0) {
            r.first = w;
            r.curve = c->curve;
            r.s = sv;
            r.dsFirst = sw - sv;
        } else if (r.second < 0) {
            r.second = w;
            r.dsSecond = sw - sv;
        }
    }
    return r;
}

double HalfEdgeMesh::edgeLength(int h, const core::MetricField& metric, int samples) const {
    if (&metric != cachedMetric_) forgetMetric(&metric);
    const int g = twin(h), k = g < 0 ? h : std::min(h, g);
    int u = origin(h), w = target(h);
    if (u > w) std::swap(u, w);
    const Point2 &pu = pos_[std::size_t(u)], &pw = pos_[std::size_t(w)];
    if (std::size_t(k) >= lengthCache_.size()) lengthCache_.resize(3 * tri_.size());
    CachedLength& c = lengthCache_[std::size_t(k)];
    if (c.generation != metricGeneration_ || c.samples != samples || c.a != pu || c.b != pw)
        c = {pu, pw, core::integratedLength(metric, pu, pw, samples), samples, metricGeneration_};
    return c.length;
}

void HalfEdgeMesh::slideOnCurve(int v, double ds) {
    const CurveNeighbours n = curveNeighbours(v);
    if (n.first < 0 || n.second < 0) return;
    for (int w : {n.first, n.second}) {
        ConstraintInfo& c = constraints_[key(v, w)];
        (v < w ? c.sLow : c.sHigh) += ds;
    }
    pos_[std::size_t(v)] = curves_[std::size_t(n.curve)].at(n.s + ds);
}

// ---------------------------------------------------------------- output

core::TriMesh HalfEdgeMesh::toTriMesh() const {
    std::vector<int> index;
    return toTriMesh(index);
}

core::TriMesh HalfEdgeMesh::toTriMesh(std::vector<int>& index) const {
    core::TriMesh m;
    index.assign(pos_.size(), -1);
    for (int v = 0; v < vertexSlots(); ++v) {
        if (!vertexAlive(v)) continue;
        index[std::size_t(v)] = int(m.vertices.size());
        m.vertices.push_back(pos_[std::size_t(v)]);
        if (!vertexMarkers_.empty()) m.vertexMarkers.push_back(vertexMarkers_[std::size_t(v)]);
        for (int k = 0; k < attributeCount_; ++k)
            m.attributes.push_back(attributes_[std::size_t(v) * std::size_t(attributeCount_) + std::size_t(k)]);
    }
    m.attributeCount = attributeCount_;
    for (const auto& t : tri_)
        if (t[0] >= 0)
            m.triangles.push_back({index[std::size_t(t[0])], index[std::size_t(t[1])], index[std::size_t(t[2])]});
    for (const auto& [k, c] : constraints_) {
        if (!c.listed) continue;
        m.edges.push_back({index[std::size_t(k >> 32)], index[std::size_t(k & 0xffffffffu)], c.marker});
    }
    std::sort(m.edges.begin(), m.edges.end(), [](const core::ConstrainedEdge& x, const core::ConstrainedEdge& y) {
        return std::pair(x.a, x.b) < std::pair(y.a, y.b);
    });
    return m;
}

}  // namespace riemesh::refine
