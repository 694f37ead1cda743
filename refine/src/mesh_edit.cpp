/// \file mesh_edit.cpp
/// Local editing operations of HalfEdgeMesh: flip, split, collapse.

#include "riemesh/refine/mesh_topology.hpp"

#include "optimize_detail.hpp"

#include <algorithm>
#include <cmath>

namespace riemesh::refine {

namespace {

/// Triangles around v (each once), counter-clockwise.
std::vector<int> ringTriangles(const HalfEdgeMesh& m, int v) {
    std::vector<int> r;
    m.forEachOutgoing(v, [&r](int h) { r.push_back(h / 3); });
    return r;
}

}  // namespace

void HalfEdgeMesh::refreshHandle(int v, int h) {
    // Rotate clockwise until the boundary (or back to the start).
    const int start = h;
    while (true) {
        const int g = twin_[std::size_t(h)];
        if (g < 0) break;
        h = next(g);
        if (h == start) break;
    }
    out_[std::size_t(v)] = h;
}

int HalfEdgeMesh::newTriangle() {
    if (!freeTris_.empty()) {
        const int t = freeTris_.back();
        freeTris_.pop_back();
        return t;
    }
    tri_.push_back({-1, -1, -1});
    twin_.insert(twin_.end(), {-1, -1, -1});
    return int(tri_.size()) - 1;
}

int HalfEdgeMesh::newVertex(const Point2& p, int a, int b, double w) {
    const int v = int(pos_.size());
    pos_.push_back(p);
    out_.push_back(-1);
    kind_.push_back(VertexKind::Interior);
    for (int k = 0; k < attributeCount_; ++k) {
        const std::size_t n = std::size_t(attributeCount_);
        attributes_.push_back((1 - w) * attributes_[std::size_t(a) * n + std::size_t(k)] +
                              w * attributes_[std::size_t(b) * n + std::size_t(k)]);
    }
    if (!vertexMarkers_.empty()) vertexMarkers_.push_back(0);
    return v;
}

void HalfEdgeMesh::retriangulate(const std::vector<int>& oldTris, const std::vector<std::array<int, 3>>& newTris,
                                 int renameFrom, int renameTo) {
    auto inOld = [&oldTris](int t) { return std::find(oldTris.begin(), oldTris.end(), t) != oldTris.end(); };
    auto rename = [&](int v) { return v == renameFrom ? renameTo : v; };
    struct Outer {
        int from, to, twin;
    };
    std::vector<Outer> outer;
    std::vector<int> verts;
    // An outgoing half-edge outside the region for each vertex, if any (handles may point into it):
    // both ends of an edge shared with an outside triangle get one, since a vertex that keeps no
    // triangle of the region (the apex of a collapsed ear) may touch the outside only as target(h).
    std::vector<std::pair<int, int>> outside;
    for (int t : oldTris)
        for (int k = 0; k < 3; ++k) {
            const int h = 3 * t + k, x = twin_[std::size_t(h)];
            if (x < 0 || !inOld(x / 3)) outer.push_back({rename(origin(h)), rename(target(h)), x});
            if (x >= 0 && !inOld(x / 3)) {
                outside.emplace_back(origin(h), next(x));
                outside.emplace_back(target(h), x);
            }
            verts.push_back(origin(h));
        }
    std::vector<int> slots;
    for (std::size_t i = 0; i < newTris.size(); ++i) slots.push_back(i < oldTris.size() ? oldTris[i] : newTriangle());
    for (std::size_t i = newTris.size(); i < oldTris.size(); ++i) {
        const int t = oldTris[i];
        tri_[std::size_t(t)] = {-1, -1, -1};
        for (int k = 0; k < 3; ++k) twin_[std::size_t(3 * t + k)] = -1;
        freeTris_.push_back(t);
    }
    for (std::size_t i = 0; i < newTris.size(); ++i) tri_[std::size_t(slots[i])] = newTris[i];
    std::vector<char> matched(outer.size(), 0);
    for (int t : slots)
        for (int k = 0; k < 3; ++k) {
            const int h = 3 * t + k, a = origin(h), b = target(h);
            int tw = -1;
            for (int s : slots)
                for (int j = 0; j < 3 && tw < 0; ++j)
                    if (origin(3 * s + j) == b && target(3 * s + j) == a) tw = 3 * s + j;
            if (tw < 0)
                for (std::size_t i = 0; i < outer.size(); ++i)
                    if (outer[i].from == a && outer[i].to == b) {
                        tw = outer[i].twin;
                        matched[i] = 1;
                        if (tw >= 0) twin_[std::size_t(tw)] = h;
                        break;
                    }
            twin_[std::size_t(h)] = tw;
        }
    for (std::size_t i = 0; i < outer.size(); ++i)
        if (!matched[i] && outer[i].twin >= 0) twin_[std::size_t(outer[i].twin)] = -1;
    for (int t : slots)
        for (int k = 0; k < 3; ++k) verts.push_back(tri_[std::size_t(t)][std::size_t(k)]);
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    for (int v : verts) {
        if (v == renameFrom) continue;
        int h = -1;
        for (int t : slots)
            for (int k = 0; k < 3; ++k)
                if (tri_[std::size_t(t)][std::size_t(k)] == v) h = 3 * t + k;
        for (const auto& [w, g] : outside)
            if (h < 0 && w == v) h = g;
        if (h >= 0)
            refreshHandle(v, h);
        else
            out_[std::size_t(v)] = -1;  // no triangle left: unreferenced
    }
}

// ---------------------------------------------------------------- flip

bool HalfEdgeMesh::canFlip(int h) const {
    const int g = twin(h);
    if (g < 0 || isConstrained(h)) return false;
    const int a = origin(h), b = target(h), c = origin(prev(h)), d = origin(prev(g));
    if (c == d || findHalfEdge(c, d) >= 0) return false;
    const Point2 &pa = position(a), &pb = position(b), &pc = position(c), &pd = position(d);
    return detail::positiveTriangle(pa, pd, pc) && detail::positiveTriangle(pd, pb, pc);
}

bool HalfEdgeMesh::flip(int h) {
    const int g = twin(h);
    if (g < 0 || isConstrained(h)) return false;
    const int a = origin(h), b = target(h), c = origin(prev(h)), d = origin(prev(g));
    if (c == d || findHalfEdge(c, d) >= 0) return false;
    retriangulate({h / 3, g / 3}, {{{a, d, c}}, {{d, b, c}}}, -1, -1);
    return true;
}

// ---------------------------------------------------------------- split

Point2 HalfEdgeMesh::splitPoint(int h, const Point2& p) const {
    const int a = origin(h), b = target(h);
    const ConstraintInfo* c = twin(h) < 0 || isConstrained(h) ? constraint(a, b) : nullptr;
    if (!c) return p;
    return curves_[std::size_t(c->curve)].at(0.5 * (c->sLow + c->sHigh));
}

int HalfEdgeMesh::split(int h, const Point2& p) {
    const int a = origin(h), b = target(h), g = twin(h);
    const ConstraintInfo* cp = constraint(a, b);
    const Point2 q = splitPoint(h, p);
    const double len = (position(b) - position(a)).squaredNorm();
    const double w = len > 0 ? std::clamp((q - position(a)).dot(position(b) - position(a)) / len, 0.0, 1.0) : 0.5;
    const int m = newVertex(q, a, b, w);
    if (cp) {
        const ConstraintInfo c = *cp;
        constraints_.erase(key(a, b));
        const double sA = a < b ? c.sLow : c.sHigh, sB = a < b ? c.sHigh : c.sLow, sM = 0.5 * (sA + sB);
        ConstraintInfo ca = c, cb = c;
        ca.sLow = a < m ? sA : sM;
        ca.sHigh = a < m ? sM : sA;
        cb.sLow = b < m ? sB : sM;
        cb.sHigh = b < m ? sM : sB;
        constraints_[key(a, m)] = ca;
        constraints_[key(b, m)] = cb;
        kind_[std::size_t(m)] = VertexKind::Curve;
        if (!vertexMarkers_.empty()) {
            const int ma = vertexMarkers_[std::size_t(a)], mb = vertexMarkers_[std::size_t(b)];
            vertexMarkers_[std::size_t(m)] = c.marker != 0 ? c.marker : (ma == mb && ma != 0 ? ma : 1);
        }
    }
    const int c = origin(prev(h));
    std::vector<int> oldTris{h / 3};
    std::vector<std::array<int, 3>> tris{{{a, m, c}}, {{m, b, c}}};
    if (g >= 0) {
        const int d = origin(prev(g));
        oldTris.push_back(g / 3);
        tris.push_back({{b, m, d}});
        tris.push_back({{m, a, d}});
    }
    retriangulate(oldTris, tris, -1, -1);
    return m;
}

// ---------------------------------------------------------------- collapse

std::vector<int> HalfEdgeMesh::neighbourVertices(int v) const {
    std::vector<int> out;
    int last = -1;
    forEachOutgoing(v, [&](int e) {
        out.push_back(target(e));
        last = e;
    });
    if (onBoundary(v)) out.push_back(origin(prev(last)));
    return out;
}

bool HalfEdgeMesh::collapseAllowed(int a, int b) const {
    const int hab = findHalfEdge(a, b), hba = findHalfEdge(b, a);
    if (hab < 0 && hba < 0) return false;
    if (kind(a) == VertexKind::Corner || liveTriangles() <= 3) return false;
    const bool constrained = constraint(a, b) != nullptr;
    if (kind(a) == VertexKind::Curve && !constrained) return false;
    const int c = hab >= 0 ? origin(prev(hab)) : -1, d = hba >= 0 ? origin(prev(hba)) : -1;
    const std::vector<int> na = neighbourVertices(a), nb = neighbourVertices(b);
    for (int x : na)
        if (x != c && x != d && std::find(nb.begin(), nb.end(), x) != nb.end()) return false;
    for (int x : {c, d})
        if (x >= 0 && constraint(a, x) && constraint(b, x)) return false;
    return true;
}

Point2 HalfEdgeMesh::collapsePoint(int, int b, const Point2& p) const {
    return kind(b) == VertexKind::Interior ? p : position(b);
}

bool HalfEdgeMesh::collapse(int a, int b, const Point2& p) {
    if (!collapseAllowed(a, b)) return false;
    const Point2 q = collapsePoint(a, b, p);
    // Constraint bookkeeping: a curve vertex a hands its other constrained edge (a, w) to b.
    if (kind(a) == VertexKind::Curve) {
        const CurveNeighbours n = curveNeighbours(a);
        const int w = n.first == b ? n.second : n.first;
        const ConstraintInfo ab = constraints_.at(key(a, b)), aw = constraints_.at(key(a, w));
        const double saAB = a < b ? ab.sLow : ab.sHigh, sB = a < b ? ab.sHigh : ab.sLow;
        const double saAW = a < w ? aw.sLow : aw.sHigh, sW = (a < w ? aw.sHigh : aw.sLow) + (saAB - saAW);
        constraints_.erase(key(a, b));
        constraints_.erase(key(a, w));
        ConstraintInfo bw = aw;
        bw.sLow = b < w ? sB : sW;
        bw.sHigh = b < w ? sW : sB;
        constraints_[key(b, w)] = bw;
    }
    std::vector<int> oldTris = ringTriangles(*this, a);
    std::vector<std::array<int, 3>> tris;
    for (int t : oldTris) {
        std::array<int, 3> x = tri_[std::size_t(t)];
        if (std::find(x.begin(), x.end(), b) != x.end()) continue;
        for (int& v : x)
            if (v == a) v = b;
        tris.push_back(x);
    }
    // Put the surviving triangles first so that deleted slots are the trailing ones.
    std::stable_partition(oldTris.begin(), oldTris.end(), [&](int t) {
        const auto& x = tri_[std::size_t(t)];
        return std::find(x.begin(), x.end(), b) == x.end();
    });
    retriangulate(oldTris, tris, a, b);
    pos_[std::size_t(b)] = q;
    out_[std::size_t(a)] = -1;
    return true;
}

}  // namespace riemesh::refine
