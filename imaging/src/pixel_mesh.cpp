#include "pixel_mesh.hpp"

#include "riemesh/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace riemesh::imaging::detail {

namespace {
inline core::Point2 pixelPoint(long p, int width) { return {double(p % width), double(p / width)}; }
inline std::uint64_t edgeKey(int a, int b) { return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b); }
}  // namespace

PixelMesh::PixelMesh(const core::TriMesh& mesh, const PixelMap& map, const ImageValues& image,
                     std::vector<double> values)
    : image_(image), pos_(mesh.vertices), tri_(mesh.triangles), values_(std::move(values)) {
    if (map.start.size() != tri_.size() + 1 || map.width != image.width || map.height != image.height)
        throw core::InputError("PixelMesh: pixel map does not match the mesh or the image");
    nbr_.assign(tri_.size(), {-1, -1, -1});
    std::unordered_map<std::uint64_t, int> half;
    half.reserve(tri_.size() * 3);
    for (int t = 0; t < int(tri_.size()); ++t)
        for (int k = 0; k < 3; ++k) half[edgeKey(tri_[t][k], tri_[t][(k + 1) % 3])] = t;
    for (int t = 0; t < int(tri_.size()); ++t)
        for (int k = 0; k < 3; ++k) {
            const auto it = half.find(edgeKey(tri_[t][(k + 1) % 3], tri_[t][k]));
            if (it != half.end()) nbr_[t][k] = it->second;
        }
    pix_.resize(tri_.size());
    for (std::size_t t = 0; t < tri_.size(); ++t)
        pix_[t].assign(map.pixels.begin() + map.start[t], map.pixels.begin() + map.start[t + 1]);
}

double PixelMesh::pixelError(long p, int t) const {
    const auto& tr = tri_[std::size_t(t)];
    const auto w = barycentric(pos_[tr[0]], pos_[tr[1]], pos_[tr[2]], pixelPoint(p, image_.width));
    const std::size_t ch = std::size_t(image_.channels);
    double e = 0;
    for (std::size_t k = 0; k < ch; ++k) {
        const double f = w[0] * values_[std::size_t(tr[0]) * ch + k] + w[1] * values_[std::size_t(tr[1]) * ch + k] +
                         w[2] * values_[std::size_t(tr[2]) * ch + k];
        const double d = f - image_.data[std::size_t(p) * ch + k];
        e += d * d;
    }
    return e;
}

double PixelMesh::triangleError(int t) const {
    double e = 0;
    for (std::uint32_t p : pix_[std::size_t(t)]) e += pixelError(long(p), t);
    return e;
}

int PixelMesh::owner(long p, const int* cands, int n) const {
    const core::Point2 q = pixelPoint(p, image_.width);
    int best = cands[0];
    double bestMin = -1e300;
    for (int i = 0; i < n; ++i) {
        const auto& tr = tri_[std::size_t(cands[i])];
        const auto w = barycentric(pos_[tr[0]], pos_[tr[1]], pos_[tr[2]], q);
        const double m = std::min({w[0], w[1], w[2]});
        if (m >= -kInsideTolerance) return cands[i];
        if (m > bestMin) bestMin = m, best = cands[i];
    }
    return best;
}

void PixelMesh::replaceNeighbour(int x, int p, int q, int with) {
    if (x < 0) return;
    for (int k = 0; k < 3; ++k) {
        const int a = tri_[x][k], b = tri_[x][(k + 1) % 3];
        if ((a == p && b == q) || (a == q && b == p)) nbr_[x][k] = with;
    }
}

double PixelMesh::tryFlip(int t, int k, double minGain, double minDoubleArea) {
    const int u = nbr_[t][k];
    if (u < 0) return 0;
    const int a = tri_[t][k], b = tri_[t][(k + 1) % 3], c = tri_[t][(k + 2) % 3];
    int m = 0;
    while (m < 3 && !(tri_[u][m] == b && tri_[u][(m + 1) % 3] == a)) ++m;
    if (m == 3) return 0;
    const int d = tri_[u][(m + 2) % 3];
    if (core::orient2d(pos_[a], pos_[d], pos_[c]) < minDoubleArea ||
        core::orient2d(pos_[d], pos_[b], pos_[c]) < minDoubleArea)
        return 0;
    // the edge c-d must not exist already (it cannot in a valid planar mesh with a convex quad)
    const double before = triangleError(t) + triangleError(u);
    const int nca = nbr_[t][(k + 2) % 3], nbc = nbr_[t][(k + 1) % 3];
    const int nad = nbr_[u][(m + 1) % 3], ndb = nbr_[u][(m + 2) % 3];
    const std::array<int, 3> oldT = tri_[t], oldU = tri_[u];
    tri_[t] = {a, d, c};
    tri_[u] = {d, b, c};
    std::vector<std::uint32_t> pt, pu;
    double after = 0;
    const int cands[2] = {t, u};
    for (const auto* list : {&pix_[t], &pix_[u]})
        for (std::uint32_t p : *list) {
            const int o = owner(long(p), cands, 2);
            (o == t ? pt : pu).push_back(p);
            after += pixelError(long(p), o);
        }
    if (before - after <= minGain) {
        tri_[t] = oldT, tri_[u] = oldU;
        return 0;
    }
    nbr_[t] = {nad, u, nca};
    nbr_[u] = {ndb, t, nbc};
    replaceNeighbour(nad, a, d, t);
    replaceNeighbour(nbc, b, c, u);
    pix_[t] = std::move(pt), pix_[u] = std::move(pu);
    return before - after;
}

void PixelMesh::pushEdges(int t, std::vector<std::array<int, 2>>& queue) const {
    for (int k = 0; k < 3; ++k)
        if (nbr_[t][k] >= 0) queue.push_back({t, k});
}

std::vector<std::array<int, 2>> PixelMesh::interiorEdges() const {
    std::vector<std::array<int, 2>> out;
    for (int t = 0; t < int(tri_.size()); ++t)
        for (int k = 0; k < 3; ++k)
            if (nbr_[t][k] > t) out.push_back({t, k});
    return out;
}

std::size_t PixelMesh::flipSweep(std::vector<std::array<int, 2>> queue, double minGain, double minDoubleArea,
                                 std::size_t maxFlips) {
    std::size_t flips = 0;
    while (!queue.empty() && flips < maxFlips) {
        const auto [t, k] = queue.back();
        queue.pop_back();
        const int u = nbr_[t][k];
        if (u < 0) continue;
        if (tryFlip(t, k, minGain, minDoubleArea) > 0) {
            ++flips;
            pushEdges(t, queue);
            pushEdges(u, queue);
        }
    }
    return flips;
}

long PixelMesh::worstInteriorPixel(int t, double minDoubleArea) const {
    const auto& tr = tri_[std::size_t(t)];
    long best = -1;
    double bestErr = 0;
    for (std::uint32_t p : pix_[std::size_t(t)]) {
        const core::Point2 q = pixelPoint(long(p), image_.width);
        if (core::orient2d(pos_[tr[0]], pos_[tr[1]], q) < minDoubleArea ||
            core::orient2d(pos_[tr[1]], pos_[tr[2]], q) < minDoubleArea ||
            core::orient2d(pos_[tr[2]], pos_[tr[0]], q) < minDoubleArea)
            continue;
        const double e = pixelError(long(p), t);
        if (e > bestErr) bestErr = e, best = long(p);
    }
    return best;
}

int PixelMesh::splitAtPixel(int t, long pixel) {
    const int v = int(pos_.size());
    pos_.push_back(pixelPoint(pixel, image_.width));
    const std::size_t ch = std::size_t(image_.channels);
    for (std::size_t k = 0; k < ch; ++k) values_.push_back(image_.data[std::size_t(pixel) * ch + k]);
    const int a = tri_[t][0], b = tri_[t][1], c = tri_[t][2];
    const int nab = nbr_[t][0], nbc = nbr_[t][1], nca = nbr_[t][2];
    const int t1 = int(tri_.size()), t2 = t1 + 1;
    tri_[t] = {a, b, v};
    tri_.push_back({b, c, v});
    tri_.push_back({c, a, v});
    nbr_[t] = {nab, t1, t2};
    nbr_.push_back({nbc, t2, t});
    nbr_.push_back({nca, t, t1});
    replaceNeighbour(nbc, b, c, t1);
    replaceNeighbour(nca, c, a, t2);
    std::vector<std::uint32_t> old = std::move(pix_[t]);
    pix_[t].clear();
    pix_.emplace_back();
    pix_.emplace_back();
    const int cands[3] = {t, t1, t2};
    for (std::uint32_t p : old) pix_[std::size_t(owner(long(p), cands, 3))].push_back(p);
    lastSplit_ = {t, t1, t2};
    return v;
}

core::TriMesh PixelMesh::toTriMesh() const {
    core::TriMesh m;
    m.vertices = pos_;
    m.triangles = tri_;
    m.attributeCount = image_.channels;
    m.attributes = values_;
    return m;
}

PixelMap PixelMesh::toPixelMap() const {
    PixelMap map;
    map.width = image_.width;
    map.height = image_.height;
    map.triangle.assign(image_.pixelCount(), -1);
    map.weights.assign(image_.pixelCount(), {0.f, 0.f, 0.f});
    for (int t = 0; t < int(tri_.size()); ++t) {
        const auto& tr = tri_[std::size_t(t)];
        for (std::uint32_t p : pix_[std::size_t(t)]) {
            const auto w = barycentric(pos_[tr[0]], pos_[tr[1]], pos_[tr[2]], pixelPoint(long(p), image_.width));
            map.triangle[p] = t;
            map.weights[p] = {float(w[0]), float(w[1]), float(w[2])};
        }
    }
    rebuildTrianglePixelLists(map, tri_.size());
    return map;
}

}  // namespace riemesh::imaging::detail
