/// \file rmz_delaunay.cpp
/// Exact incremental Delaunay triangulation of pixel-lattice points (see rmz_delaunay.hpp).

#include "rmz_delaunay.hpp"

#include <algorithm>
#include <stdexcept>

namespace riemesh::imaging::detail {

namespace {
__extension__ typedef __int128 Int128;  ///< exact in-circle determinants need 128 bits
}  // namespace

LatticeDelaunay::LatticeDelaunay(int width, int height) : width_(width) {
    if (width < 2 || height < 2 || width > 32768 || height > 32768)
        throw std::invalid_argument("lattice Delaunay: sides must be in [2, 32768] pixels");
    pts_ = {{0, 0}, {width - 1, 0}, {width - 1, height - 1}, {0, height - 1}};
    tri_ = {{0, 1, 2}, {0, 2, 3}};
    nbr_ = {{-1, 1, -1}, {-1, -1, 0}};
    // Triangle 1 is (0,2,3); its edge opposite vertex 3 (the diagonal 0-2) faces vertex 1.
    rotate(1, 2);  // corner 0 is now vertex 3
    std::vector<int> stack{1};
    legalize(stack);
}

std::int64_t LatticeDelaunay::orientPoint(int a, int b, LatticePoint p) const {
    const LatticePoint &pa = pts_[std::size_t(a)], &pb = pts_[std::size_t(b)];
    return std::int64_t(pb.x - pa.x) * (p.y - pa.y) - std::int64_t(pb.y - pa.y) * (p.x - pa.x);
}

std::int64_t LatticeDelaunay::orient(int a, int b, int c) const { return orientPoint(a, b, pts_[std::size_t(c)]); }

int LatticeDelaunay::indexIn(int t, int v) const {
    const auto& tr = tri_[std::size_t(t)];
    return tr[0] == v ? 0 : tr[1] == v ? 1 : 2;
}

void LatticeDelaunay::rotate(int t, int k) {
    auto& tr = tri_[std::size_t(t)];
    auto& nb = nbr_[std::size_t(t)];
    std::rotate(tr.begin(), tr.begin() + k, tr.end());
    std::rotate(nb.begin(), nb.begin() + k, nb.end());
}

void LatticeDelaunay::relink(int t, int from, int to) {
    if (t < 0) return;
    for (int& n : nbr_[std::size_t(t)])
        if (n == from) {
            n = to;
            return;
        }
}

bool LatticeDelaunay::mustFlip(int t, int d) const {
    const auto& tr = tri_[std::size_t(t)];
    const LatticePoint &p = pts_[std::size_t(tr[0])], &a = pts_[std::size_t(tr[1])], &b = pts_[std::size_t(tr[2])];
    const LatticePoint& q = pts_[std::size_t(d)];
    const Int128 adx = p.x - q.x, ady = p.y - q.y, bdx = a.x - q.x, bdy = a.y - q.y, cdx = b.x - q.x, cdy = b.y - q.y;
    const Int128 det = (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy) +
                       (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy) +
                       (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady);
    if (det != 0) return det > 0;
    // Co-circular: the diagonal avoids the corner of largest raster index.
    auto rank = [&](const LatticePoint& u) { return std::int64_t(u.y) * width_ + u.x; };
    return std::max(rank(a), rank(b)) > std::max(rank(p), rank(q));
}

int LatticeDelaunay::locate(LatticePoint p) const {
    int t = last_;
    const std::size_t maxSteps = 4 * tri_.size() + 16;
    for (std::size_t step = 0; step < maxSteps; ++step) {
        const auto& tr = tri_[std::size_t(t)];
        int next = -2;
        for (int k = 0; k < 3; ++k)
            if (orientPoint(tr[std::size_t((k + 1) % 3)], tr[std::size_t((k + 2) % 3)], p) < 0) {
                next = nbr_[std::size_t(t)][std::size_t(k)];
                break;
            }
        if (next == -2) return t;
        if (next < 0) throw std::invalid_argument("lattice Delaunay: point outside the rectangle");
        t = next;
    }
    for (std::size_t u = 0; u < tri_.size(); ++u) {  // never reached for a Delaunay triangulation
        const auto& tr = tri_[u];
        if (orientPoint(tr[0], tr[1], p) >= 0 && orientPoint(tr[1], tr[2], p) >= 0 && orientPoint(tr[2], tr[0], p) >= 0)
            return int(u);
    }
    throw std::invalid_argument("lattice Delaunay: point outside the rectangle");
}

void LatticeDelaunay::splitTriangle(int t, int p) {
    const auto [a, b, c] = tri_[std::size_t(t)];
    const auto [na, nb, nc] = nbr_[std::size_t(t)];
    const int t1 = int(tri_.size()), t2 = t1 + 1;
    tri_[std::size_t(t)] = {p, b, c};
    nbr_[std::size_t(t)] = {na, t1, t2};
    tri_.push_back({p, c, a});
    nbr_.push_back({nb, t2, t});
    tri_.push_back({p, a, b});
    nbr_.push_back({nc, t, t1});
    relink(nb, t, t1);
    relink(nc, t, t2);
    std::vector<int> stack{t, t1, t2};
    legalize(stack);
}

void LatticeDelaunay::splitEdge(int t, int k, int p) {
    rotate(t, k);  // p lies on the edge b-c opposite corner 0 = a
    const auto [a, b, c] = tri_[std::size_t(t)];
    const auto [u, nca, nab] = nbr_[std::size_t(t)];
    const int t2 = int(tri_.size()), u2 = t2 + 1;
    const bool inner = u >= 0;
    // New triangles, each with p as corner 0: t = (p,a,b), t2 = (p,c,a), u = (p,d,c), u2 = (p,b,d).
    tri_[std::size_t(t)] = {p, a, b};
    nbr_[std::size_t(t)] = {nab, inner ? u2 : -1, t2};
    tri_.push_back({p, c, a});
    nbr_.push_back({nca, t, inner ? u : -1});
    relink(nca, t, t2);
    std::vector<int> stack{t, t2};
    if (inner) {
        rotate(u, (indexIn(u, b) + 1) % 3);  // u = (d, c, b)
        const int d = tri_[std::size_t(u)][0];
        const int nbd = nbr_[std::size_t(u)][1], ndc = nbr_[std::size_t(u)][2];
        tri_[std::size_t(u)] = {p, d, c};
        nbr_[std::size_t(u)] = {ndc, t2, u2};
        tri_.push_back({p, b, d});
        nbr_.push_back({nbd, u, t});
        relink(nbd, u, u2);
        stack.push_back(u);
        stack.push_back(u2);
    }
    legalize(stack);
}

void LatticeDelaunay::flip(int t) {
    // t = (p, a, b), u across a-b holds (b, a, d) -> t = (p, a, d), u = (p, d, b).
    const auto [p, a, b] = tri_[std::size_t(t)];
    const int u = nbr_[std::size_t(t)][0];
    const int nbp = nbr_[std::size_t(t)][1], npa = nbr_[std::size_t(t)][2];
    const int ia = indexIn(u, a), ib = indexIn(u, b);
    const int d = tri_[std::size_t(u)][std::size_t(3 - ia - ib)];
    const int nad = nbr_[std::size_t(u)][std::size_t(ib)], ndb = nbr_[std::size_t(u)][std::size_t(ia)];
    tri_[std::size_t(t)] = {p, a, d};
    nbr_[std::size_t(t)] = {nad, u, npa};
    tri_[std::size_t(u)] = {p, d, b};
    nbr_[std::size_t(u)] = {ndb, nbp, t};
    relink(nad, u, t);
    relink(nbp, t, u);
}

void LatticeDelaunay::legalize(std::vector<int>& stack) {
    // Every triangle on the stack has the new point as corner 0; its opposite edge is checked.
    while (!stack.empty()) {
        const int t = stack.back();
        stack.pop_back();
        touched_.push_back(t);
        const int u = nbr_[std::size_t(t)][0];
        if (u < 0) continue;
        const auto& tr = tri_[std::size_t(t)];
        const auto& ut = tri_[std::size_t(u)];
        const int d = ut[std::size_t(3 - indexIn(u, tr[1]) - indexIn(u, tr[2]))];
        if (!mustFlip(t, d)) continue;
        flip(t);
        stack.push_back(t);
        stack.push_back(u);
    }
}

int LatticeDelaunay::insert(int x, int y) {
    const LatticePoint p{x, y};
    const LatticePoint& hi = pts_[2];
    if (x < 0 || y < 0 || x > hi.x || y > hi.y)
        throw std::invalid_argument("lattice Delaunay: point outside the rectangle");
    const int t = locate(p);
    const auto& tr = tri_[std::size_t(t)];
    int zeros = 0, onEdge = -1;
    for (int k = 0; k < 3; ++k)
        if (orientPoint(tr[std::size_t((k + 1) % 3)], tr[std::size_t((k + 2) % 3)], p) == 0) ++zeros, onEdge = k;
    if (zeros >= 2) throw std::invalid_argument("lattice Delaunay: point inserted twice");
    const int v = int(pts_.size());
    pts_.push_back(p);
    touched_.clear();
    if (zeros == 0)
        splitTriangle(t, v);
    else
        splitEdge(t, onEdge, v);
    last_ = touched_.empty() ? t : touched_.back();
    return v;
}

std::vector<std::vector<int>> LatticeDelaunay::adjacency() const {
    std::vector<std::vector<int>> adj(pts_.size());
    for (const auto& t : tri_)
        for (int k = 0; k < 3; ++k) {
            adj[std::size_t(t[std::size_t(k)])].push_back(t[std::size_t((k + 1) % 3)]);
            adj[std::size_t(t[std::size_t(k)])].push_back(t[std::size_t((k + 2) % 3)]);
        }
    for (auto& a : adj) {
        std::sort(a.begin(), a.end());
        a.erase(std::unique(a.begin(), a.end()), a.end());
    }
    return adj;
}

}  // namespace riemesh::imaging::detail
