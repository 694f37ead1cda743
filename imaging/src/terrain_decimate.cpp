// Error-preserving decimation of the terrain mesh: an interior vertex v is collapsed onto a
// neighbour w when every triangle of the new fan around w is counter-clockwise with no angle
// below options.minAngleDeg, adds no edge that w already has, and stays within the bound at every
// pixel centre it covers. Then Delaunay flips wherever both new triangles keep the bound.

#include "terrain_mesher.hpp"

#include <algorithm>
#include <cmath>

namespace riemesh::imaging::detail {

bool TerrainMesher::ringOf(int v, std::vector<int>& ring) const {
    ring.clear();
    const int start = verts_[std::size_t(v)].tri;
    if (start < 0) return false;
    int t = start;
    do {
        ring.push_back(t);
        const Tri& T = tris_[std::size_t(t)];
        int i = 0;
        while (T.v[std::size_t(i)] != v) ++i;
        t = T.n[std::size_t((i + 1) % 3)];            // across (v[i+2], v): the next triangle counter-clockwise
        if (t < 0 || ring.size() > 64) return false;  // a boundary vertex (or a huge fan: left alone)
    } while (t != start);
    return true;
}

bool TerrainMesher::joinedTo(int w, std::vector<int>& joined) const {
    joined.clear();
    const int start = verts_[std::size_t(w)].tri;
    int t = start;
    for (int dir = 0; dir < 2; ++dir) {  // counter-clockwise until back at the start or the boundary, then clockwise
        while (t >= 0) {
            const Tri& T = tris_[std::size_t(t)];
            int i = 0;
            while (T.v[std::size_t(i)] != w) ++i;
            joined.push_back(T.v[std::size_t((i + 1) % 3)]);
            joined.push_back(T.v[std::size_t((i + 2) % 3)]);
            t = T.n[std::size_t((i + (dir == 0 ? 1 : 2)) % 3)];
            if (joined.size() > 256) return false;
            if (t == start) return true;
        }
        t = start;
    }
    return true;
}

namespace {

/// Whether (a, b, c) is counter-clockwise with its smallest angle's sine squared above minSin2.
bool wellShaped(LatticePoint a, LatticePoint b, LatticePoint c, double minSin2) {
    const double area2 = double(orient(a, b, c));
    if (area2 <= 0) return false;
    auto len2 = [](LatticePoint p, LatticePoint q) {
        return double(q.x - p.x) * (q.x - p.x) + double(q.y - p.y) * (q.y - p.y);
    };
    const double ab = len2(a, b), bc = len2(b, c), ca = len2(c, a);
    const double shortest = std::min({ab, bc, ca});
    // The smallest angle lies between the two longest edges: sin = area2 / sqrt(l1 l2).
    const double l1l2 = shortest == ab ? bc * ca : shortest == bc ? ab * ca : ab * bc;
    return area2 * area2 > minSin2 * l1l2;
}

/// The vertex of T after v (counter-clockwise), i.e. the ring vertex r_k of the fan triangle (v, r_k, r_k+1).
template <class Tri>
int after(const Tri& T, int v) {
    int i = 0;
    while (T.v[std::size_t(i)] != v) ++i;
    return T.v[std::size_t((i + 1) % 3)];
}

}  // namespace

bool TerrainMesher::withinBoundAt(int w, const std::vector<int>& r, std::size_t next, std::size_t prev, LatticePoint q,
                                  double h) const {
    const std::size_t m = r.size();
    const LatticePoint W = verts_[std::size_t(w)].p;
    for (std::size_t k = next; k != prev; k = (k + 1) % m) {
        const LatticePoint A = verts_[std::size_t(r[k])].p, B = verts_[std::size_t(r[(k + 1) % m])].p;
        if (orient(W, A, q) < 0 || orient(A, B, q) < 0 || orient(B, W, q) < 0) continue;
        const Plane pl(W, A, B, verts_[std::size_t(w)].z, verts_[std::size_t(r[k])].z,
                       verts_[std::size_t(r[(k + 1) % m])].z);
        return std::abs(pl.at(q.x, q.y) - h) <= options_.maxError;
    }
    return true;  // covered by the two removed triangles' outer edges only: the full test decides
}

bool TerrainMesher::tryCollapse(int v, int w, std::vector<int>& ring) {
    const std::size_t m = ring.size();
    std::vector<int>& r = ringVertices_;
    r.resize(m);
    for (std::size_t k = 0; k < m; ++k) r[k] = after(tris_[std::size_t(ring[k])], v);
    const std::size_t s = std::size_t(std::find(r.begin(), r.end(), w) - r.begin());
    if (s == m) return false;
    const std::size_t prev = (s + m - 1) % m, next = (s + 1) % m;
    for (std::size_t k = next; k != prev; k = (k + 1) % m)
        if (!wellShaped(verts_[std::size_t(w)].p, verts_[std::size_t(r[k])].p, verts_[std::size_t(r[(k + 1) % m])].p,
                        minSin2_))
            return false;
    // Cheap necessary tests: the removed vertex's own sample and the worst samples of the old
    // fan, each under the new fan triangle that covers it.
    if (!withinBoundAt(w, r, next, prev, verts_[std::size_t(v)].p, verts_[std::size_t(v)].z)) return false;
    for (int t : ring) {
        const int q = tris_[std::size_t(t)].err.worst;
        if (q < 0) continue;
        const LatticePoint Q{q % field_.width, q / field_.width};
        if (!withinBoundAt(w, r, next, prev, Q, double(field_.values[std::size_t(q)]))) return false;
    }
    if (!joinedTo(w, joined_)) return false;
    for (std::size_t k = (next + 1) % m; k != prev; k = (k + 1) % m)
        if (std::find(joined_.begin(), joined_.end(), r[k]) != joined_.end())
            return false;  // the edge would be doubled
    std::vector<TriangleError>& errs = collapseErrors_;
    errs.clear();
    for (std::size_t k = next; k != prev; k = (k + 1) % m) {
        errs.push_back(evaluate(w, r[k], r[(k + 1) % m]));
        if (errs.back().maxError > options_.maxError) return false;
    }
    // Apply: the fan triangles except the two at w become (w, r_k, r_k+1).
    const int tA = ring[prev], tB = ring[s];
    const Tri& A = tris_[std::size_t(tA)];
    const Tri& B = tris_[std::size_t(tB)];
    int ia = 0, ib = 0;
    while (A.v[std::size_t(ia)] != v) ++ia;
    while (B.v[std::size_t(ib)] != v) ++ib;
    const int outerA = A.n[std::size_t(ia)], outerB = B.n[std::size_t(ib)];
    const int first = ring[next], last = ring[(prev + m - 1) % m];
    std::size_t e = 0;
    for (std::size_t k = next; k != prev; k = (k + 1) % m) {
        Tri& T = tris_[std::size_t(ring[k])];
        for (int& x : T.v)
            if (x == v) x = w;
        for (int x : T.v) verts_[std::size_t(x)].tri = ring[k];
        ++tris_[std::size_t(ring[k])].stamp;
        tris_[std::size_t(ring[k])].err = errs[e++];
    }
    replaceNeighbour(first, tB, outerB);
    replaceNeighbour(last, tA, outerA);
    replaceNeighbour(outerB, tB, first);
    replaceNeighbour(outerA, tA, last);
    tris_[std::size_t(tA)].alive = tris_[std::size_t(tB)].alive = 0;
    liveTriangles_ -= 2;
    verts_[std::size_t(v)].tri = -1;
    return true;
}

namespace {

/// The Morton (Z-order) code of a lattice point: nearby points get nearby codes.
std::uint64_t mortonCode(LatticePoint p) {
    auto spread = [](std::uint64_t x) {  // bit i of x to bit 2 i
        x &= 0xffffffffULL;
        x = (x | (x << 16)) & 0x0000ffff0000ffffULL;
        x = (x | (x << 8)) & 0x00ff00ff00ff00ffULL;
        x = (x | (x << 4)) & 0x0f0f0f0f0f0f0f0fULL;
        x = (x | (x << 2)) & 0x3333333333333333ULL;
        return (x | (x << 1)) & 0x5555555555555555ULL;
    };
    return spread(std::uint64_t(p.x)) | (spread(std::uint64_t(p.y)) << 1);
}

}  // namespace

void TerrainMesher::renumberSpatially() {
    std::vector<std::pair<std::uint64_t, int>> byCode;  // (Morton code, old index), sorted
    std::vector<int> vOrder{0, 1, 2, 3}, tOrder;        // the corners stay 0 .. 3
    for (int v = 4; v < int(verts_.size()); ++v)
        if (verts_[std::size_t(v)].tri >= 0) byCode.push_back({mortonCode(verts_[std::size_t(v)].p), v});
    std::sort(byCode.begin(), byCode.end());
    for (const auto& [code, v] : byCode) vOrder.push_back(v);
    byCode.clear();
    for (int t = 0; t < int(tris_.size()); ++t) {
        const Tri& T = tris_[std::size_t(t)];
        if (!T.alive) continue;
        const LatticePoint a = verts_[std::size_t(T.v[0])].p, b = verts_[std::size_t(T.v[1])].p,
                           c = verts_[std::size_t(T.v[2])].p;
        byCode.push_back({mortonCode({(a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3}), t});
    }
    std::sort(byCode.begin(), byCode.end());
    for (const auto& [code, t] : byCode) tOrder.push_back(t);
    std::vector<int> vNew(verts_.size(), -1), tNew(tris_.size(), -1);
    for (std::size_t i = 0; i < vOrder.size(); ++i) vNew[std::size_t(vOrder[i])] = int(i);
    for (std::size_t i = 0; i < tOrder.size(); ++i) tNew[std::size_t(tOrder[i])] = int(i);
    std::vector<Vert> verts(vOrder.size());
    std::vector<Tri> tris(tOrder.size());
    for (std::size_t i = 0; i < tOrder.size(); ++i) {
        Tri& T = tris[i] = tris_[std::size_t(tOrder[i])];
        T.stamp = 0;
        for (int k = 0; k < 3; ++k) {
            int& n = T.n[std::size_t(k)];
            n = n < 0 ? -1 : tNew[std::size_t(n)];
            int& v = T.v[std::size_t(k)];
            v = vNew[std::size_t(v)];
            verts[std::size_t(v)].tri = int(i);
        }
    }
    for (std::size_t i = 0; i < vOrder.size(); ++i) {
        verts[i].p = verts_[std::size_t(vOrder[i])].p;
        verts[i].z = verts_[std::size_t(vOrder[i])].z;
    }
    verts_ = std::move(verts);
    tris_ = std::move(tris);
    heap_ = {};
}

std::size_t TerrainMesher::decimate() {
    renumberSpatially();
    // A work list in Morton order of the vertices (memory and space coherent); the ring of a
    // collapsed vertex is visited again.
    std::vector<int> work;
    std::vector<std::uint8_t> listed(verts_.size(), 0);
    for (int v = 4; v < int(verts_.size()); ++v) work.push_back(v), listed[std::size_t(v)] = 1;  // corners stay
    std::size_t collapses = 0;
    std::vector<int> ring, candidates;
    for (std::size_t next = 0; next < work.size(); ++next) {
        const int v = work[next];
        listed[std::size_t(v)] = 0;
        if (!ringOf(v, ring)) continue;
        candidates.clear();
        for (int t : ring) candidates.push_back(after(tris_[std::size_t(t)], v));
        for (int w : candidates) {
            if (!tryCollapse(v, w, ring)) continue;
            ++collapses;
            for (int u : candidates)
                if (u >= 4 && !listed[std::size_t(u)]) work.push_back(u), listed[std::size_t(u)] = 1;
            break;
        }
    }
    return collapses;
}

bool TerrainMesher::flipKeepsBound(int t, int u, int j, TriangleError& et, TriangleError& eu) const {
    const Tri &T = tris_[std::size_t(t)], &U = tris_[std::size_t(u)];
    const int p = T.v[0], b = T.v[1], c = T.v[2], d = U.v[std::size_t(j)];
    // Cheap necessary test first: the old worst samples under the new pair.
    for (int q : {T.err.worst, U.err.worst}) {
        if (q < 0) continue;
        const LatticePoint Q{q % field_.width, q / field_.width};
        const double h = double(field_.values[std::size_t(q)]);
        const bool inFirst =
            orient(verts_[std::size_t(p)].p, verts_[std::size_t(d)].p, Q) <= 0;  // right of p -> d: (p, b, d)
        const int x = inFirst ? b : d, y = inFirst ? d : c;
        const Plane pl(verts_[std::size_t(p)].p, verts_[std::size_t(x)].p, verts_[std::size_t(y)].p,
                       verts_[std::size_t(p)].z, verts_[std::size_t(x)].z, verts_[std::size_t(y)].z);
        if (std::abs(pl.at(Q.x, Q.y) - h) > options_.maxError) return false;
    }
    et = evaluate(p, b, d);
    if (et.maxError > options_.maxError) return false;
    eu = evaluate(p, d, c);
    return eu.maxError <= options_.maxError;
}

std::size_t TerrainMesher::flipTowardsDelaunay() {
    std::size_t made = 0;
    std::vector<int> work, next;
    for (int t = 0; t < int(tris_.size()); ++t)
        if (tris_[std::size_t(t)].alive) work.push_back(t);
    for (int pass = 0; pass < 8 && !work.empty(); ++pass) {  // then only the triangles a flip changed
        next.clear();
        for (int t : work) {
            for (int e = 0; e < 3; ++e) {
                Tri& T = tris_[std::size_t(t)];
                if (e > 0) {  // turn the next edge opposite v[0], where shouldFlip and flip look
                    std::rotate(T.v.begin(), T.v.begin() + 1, T.v.end());
                    std::rotate(T.n.begin(), T.n.begin() + 1, T.n.end());
                }
                const int u = T.n[0];
                if (u < 0) continue;
                const Tri& U = tris_[std::size_t(u)];
                int j = 0;
                while (U.n[std::size_t(j)] != t) ++j;
                TriangleError et, eu;
                if (!shouldFlip(t, u, j) || !flipKeepsBound(t, u, j, et, eu)) continue;
                flip(t, u, j);
                tris_[std::size_t(t)].err = et;
                tris_[std::size_t(u)].err = eu;
                ++tris_[std::size_t(t)].stamp;
                ++tris_[std::size_t(u)].stamp;
                next.push_back(t);
                next.push_back(u);
                ++made;
                break;
            }
        }
        std::swap(work, next);
    }
    return made;
}

}  // namespace riemesh::imaging::detail
