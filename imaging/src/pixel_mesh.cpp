#include "pixel_mesh.hpp"

#include "parallel.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/core/internal/predicates.hpp"
#include "riemesh/imaging/approximation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace riemesh::imaging::detail {

namespace {

using core::internal::undirectedEdgeKey;
inline core::Point2 pixelPoint(long p, int width) { return {double(p % width), double(p / width)}; }
/// bary() of pixel_map.hpp, inlined here for the hot loops (same formula).
inline std::array<double, 3> bary(const core::Point2& a, const core::Point2& b, const core::Point2& c,
                                  const core::Point2& p) {
    const double d = core::orient2d(a, b, c);
    const double w1 = core::orient2d(a, p, c) / d;
    const double w2 = core::orient2d(a, b, p) / d;
    return {1.0 - w1 - w2, w1, w2};
}
}  // namespace

PixelMesh::PixelMesh(const core::TriMesh& mesh, const PixelMap& map, const ImageValues& image,
                     std::vector<double> values, int threads)
    : image_(image),
      threads_(std::max(1, threads)),
      pos_(mesh.vertices),
      tri_(mesh.triangles),
      values_(std::move(values)),
      split_(image.width) {
    if (map.start.size() != tri_.size() + 1 || map.width != image.width || map.height != image.height)
        throw core::InputError("PixelMesh: pixel map does not match the mesh or the image");
    if (image.channels < 1 || image.channels > 3)
        throw core::InputError("PixelMesh: images have 1 or 3 channels, got " + std::to_string(image.channels));
    nbr_.assign(tri_.size(), {-1, -1, -1});
    // the sides sorted by their undirected edge: the two sides of an interior edge are neighbours
    // (a sort streams through memory where a hash map of a large mesh's edges misses the cache)
    std::vector<std::pair<std::uint64_t, std::uint32_t>> sides;  // (edge, 3 t + k)
    sides.reserve(tri_.size() * 3);
    for (int t = 0; t < int(tri_.size()); ++t)
        for (int k = 0; k < 3; ++k)
            sides.emplace_back(undirectedEdgeKey(tri_[t][k], tri_[t][(k + 1) % 3]), std::uint32_t(3 * t + k));
    std::sort(sides.begin(), sides.end());
    for (std::size_t i = 0; i + 1 < sides.size(); ++i)
        if (sides[i].first == sides[i + 1].first) {
            const std::uint32_t a = sides[i].second, b = sides[i + 1].second;
            nbr_[a / 3][a % 3] = int(b / 3), nbr_[b / 3][b % 3] = int(a / 3);
            ++i;
        }
    const std::size_t ch = std::size_t(image.channels);
    pix_.assign(tri_.size(), PixelList(ch));
    scratchPix_ = scratchT_ = scratchU_ = PixelList(ch);
    ownerOf_.assign(image.pixelCount(), -1);
    mark_.assign(image.pixelCount(), 0);
    forEachTriangle([&](int t) {  // each pixel in one list: disjoint writes
        auto& list = pix_[std::size_t(t)];
        list.reserve(map.start[std::size_t(t) + 1] - map.start[std::size_t(t)]);
        for (std::size_t i = map.start[std::size_t(t)]; i < map.start[std::size_t(t) + 1]; ++i) {
            list.push(map.pixels[i], &image.data[std::size_t(map.pixels[i]) * ch]);
            ownerOf_[map.pixels[i]] = t;
        }
    });
    err_.resize(tri_.size());
    mom_.resize(tri_.size());
    forEachTriangle([&](int t) { refresh(t); });
}

bool PixelMesh::plane(int t, double (*c)[3]) const {
    const auto& tr = tri_[std::size_t(t)];
    const core::Point2 &a = pos_[tr[0]], &b = pos_[tr[1]], &q = pos_[tr[2]];
    const double d = core::orient2d(a, b, q);
    if (!(d != 0)) return false;
    const std::size_t ch = std::size_t(image_.channels);
    const double bx = b.x() - a.x(), by = b.y() - a.y(), cx = q.x() - a.x(), cy = q.y() - a.y();
    for (std::size_t k = 0; k < ch; ++k) {
        const double fa = values_[std::size_t(tr[0]) * ch + k], fb = values_[std::size_t(tr[1]) * ch + k] - fa,
                     fc = values_[std::size_t(tr[2]) * ch + k] - fa;
        const double gx = (fb * cy - fc * by) / d, gy = (fc * bx - fb * cx) / d;
        c[k][0] = fa - gx * a.x() - gy * a.y(), c[k][1] = gx, c[k][2] = gy;
    }
    return true;
}

double PixelMesh::computeError(int t) const {
    double c[4][3];
    if (!plane(t, c)) {
        double e = 0;
        for (const PixelEntry q : pix_[std::size_t(t)]) e += pixelError(long(q.p()), t);
        return e;
    }
    const std::size_t ch = std::size_t(image_.channels);
    double e = 0;
    for (const PixelEntry q : pix_[std::size_t(t)]) {
        double x, y;
        split_(q.p(), x, y);
        for (std::size_t k = 0; k < ch; ++k) {
            const double r = c[k][0] + c[k][1] * x + c[k][2] * y - q.v(k);
            e += r * r;
        }
    }
    return e;
}

double PixelMesh::totalError() const {
    double e = 0;
    for (double x : err_) e += x;
    return e;
}

std::size_t PixelMesh::coveredPixels() const {
    std::size_t n = 0;
    for (const auto& l : pix_) n += l.size();
    return n;
}

double PixelMesh::pixelError(long p, int t) const {
    const auto& tr = tri_[std::size_t(t)];
    const auto w = bary(pos_[tr[0]], pos_[tr[1]], pos_[tr[2]], pixelPoint(p, image_.width));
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

int PixelMesh::owner(const core::Point2& q, const int* cands, int n) const {
    int best = cands[0];
    double bestMin = -1e300;
    for (int i = 0; i < n; ++i) {
        const auto& tr = tri_[std::size_t(cands[i])];
        const auto w = bary(pos_[tr[0]], pos_[tr[1]], pos_[tr[2]], q);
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
    const double before = err_[std::size_t(t)] + err_[std::size_t(u)];
    const int nca = nbr_[t][(k + 2) % 3], nbc = nbr_[t][(k + 1) % 3];
    const int nad = nbr_[u][(m + 1) % 3], ndb = nbr_[u][(m + 2) % 3];
    const std::array<int, 3> oldT = tri_[t], oldU = tri_[u];
    tri_[t] = {a, d, c};
    tri_[u] = {d, b, c};
    double pt[4][3], pu[4][3];
    plane(t, pt), plane(u, pu);
    // a pixel goes to t = (a, d, c) when it is on a's side of the new edge d -> c (ties to t)
    const core::Point2 &pd = pos_[d], &pc = pos_[c];
    const std::size_t ch = std::size_t(image_.channels);
    const double limit = before - minGain;
    double et = 0, eu = 0;
    bool loses = false;  // the error already reached the limit: no gain (pixel errors are >= 0)
    for (const auto* list : {&pix_[t], &pix_[u]}) {
        for (auto it = list->begin(), end = list->end(); it != end && !loses; ++it) {
            const PixelEntry pixel = *it;
            core::Point2 q;
            split_(pixel.p(), q.x(), q.y());
            const auto& pl = core::orient2d(pd, pc, q) >= 0 ? pt : pu;
            double e = 0;
            for (std::size_t j = 0; j < ch; ++j) {
                const double r = pl[j][0] + pl[j][1] * q.x() + pl[j][2] * q.y() - pixel.v(j);
                e += r * r;
            }
            (&pl == &pt ? et : eu) += e;
            loses = et + eu >= limit;
        }
    }
    if (loses) {
        tri_[t] = oldT, tri_[u] = oldU;
        return 0;
    }
    ++edits_;
    nbr_[t] = {nad, u, nca};
    nbr_[u] = {ndb, t, nbc};
    replaceNeighbour(nad, a, d, t);
    replaceNeighbour(nbc, b, c, u);
    scratchT_.clear(), scratchU_.clear();
    for (const auto* list : {&pix_[t], &pix_[u]})
        for (const PixelEntry pixel : *list) {
            core::Point2 q;
            split_(pixel.p(), q.x(), q.y());
            const bool toT = core::orient2d(pd, pc, q) >= 0;
            (toT ? scratchT_ : scratchU_).push(pixel);
            ownerOf_[pixel.p()] = toT ? t : u;
        }
    std::swap(pix_[t], scratchT_);
    std::swap(pix_[u], scratchU_);
    computeMoments(t), computeMoments(u);
    err_[std::size_t(t)] = et, err_[std::size_t(u)] = eu;
    if (flipMarks_)
        for (int x : {a, b, c, d}) (*flipMarks_)[std::size_t(x)] = 1;
    return before - (et + eu);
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

std::vector<std::array<int, 2>> PixelMesh::edgesNear(const std::vector<char>& flags) const {
    auto near = [&](int t) {
        for (int v : tri_[std::size_t(t)])
            if (flags[std::size_t(v)]) return true;
        return false;
    };
    std::vector<std::array<int, 2>> out;
    for (int t = 0; t < int(tri_.size()); ++t) {
        if (!near(t)) continue;
        for (int k = 0; k < 3; ++k) {
            const int u = nbr_[t][k];
            if (u > t || (u >= 0 && !near(u))) out.push_back({t, k});  // each edge once
        }
    }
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
    double c[4][3];
    if (!plane(t, c)) return -1;
    const std::size_t ch = std::size_t(image_.channels);
    long best = -1;
    double bestErr = 0;
    for (const PixelEntry pixel : pix_[std::size_t(t)]) {
        core::Point2 q;
        split_(pixel.p(), q.x(), q.y());
        double e = 0;
        for (std::size_t k = 0; k < ch; ++k) {
            const double r = c[k][0] + c[k][1] * q.x() + c[k][2] * q.y() - pixel.v(k);
            e += r * r;
        }
        if (!(e > bestErr)) continue;
        if (core::orient2d(pos_[tr[0]], pos_[tr[1]], q) < minDoubleArea ||
            core::orient2d(pos_[tr[1]], pos_[tr[2]], q) < minDoubleArea ||
            core::orient2d(pos_[tr[2]], pos_[tr[0]], q) < minDoubleArea)
            continue;
        if (e > bestErr) bestErr = e, best = long(pixel.p());
    }
    return best;
}

int PixelMesh::splitAtPixel(int t, long pixel) {
    ++edits_;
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
    PixelList old(ch);
    std::swap(old, pix_[t]);
    pix_.emplace_back(ch);
    pix_.emplace_back(ch);
    const int cands[3] = {t, t1, t2};
    for (const PixelEntry pixel : old) {
        core::Point2 q;
        split_(pixel.p(), q.x(), q.y());
        const int o = owner(q, cands, 3);
        pix_[std::size_t(o)].push(pixel);
        ownerOf_[pixel.p()] = o;
    }
    err_.resize(tri_.size());
    mom_.resize(tri_.size());
    for (int x : cands) refresh(x);
    lastSplit_ = {t, t1, t2};
    if (!vertexId_.empty()) vertexId_.push_back(v), triangleId_.insert(triangleId_.end(), {t1, t2});
    return v;
}

void PixelMesh::computeMoments(int t) {
    Moments& mo = mom_[std::size_t(t)];
    mo = Moments{};
    const auto& tr = tri_[std::size_t(t)];
    const core::Point2 &a = pos_[tr[0]], &b = pos_[tr[1]], &c = pos_[tr[2]];
    const double d = core::orient2d(a, b, c);
    mo.valid = d != 0;
    if (!mo.valid) return;
    const std::size_t ch = std::size_t(image_.channels);
    // barycentric weights as affine functions: w1 = orient(a, p, c) / d, w2 = orient(a, b, p) / d
    const double bx = b.x() - a.x(), by = b.y() - a.y(), cx = c.x() - a.x(), cy = c.y() - a.y();
    const double w1x = cy / d, w1y = -cx / d, w2x = -by / d, w2y = bx / d;
    for (const PixelEntry pixel : pix_[std::size_t(t)]) {
        double px, py;
        split_(pixel.p(), px, py);
        px -= a.x(), py -= a.y();
        const double w1 = w1x * px + w1y * py, w2 = w2x * px + w2y * py, w0 = 1 - w1 - w2;
        mo.m[0] += w0 * w0, mo.m[1] += w0 * w1, mo.m[2] += w0 * w2;
        mo.m[3] += w1 * w1, mo.m[4] += w1 * w2, mo.m[5] += w2 * w2;

        for (std::size_t k = 0; k < ch; ++k) {
            const double x = pixel.v(k);
            mo.r[0][k] += w0 * x, mo.r[1][k] += w1 * x, mo.r[2][k] += w2 * x;
            mo.ii += x * x;
        }
    }
}

double PixelMesh::momentError(int t) const {
    const Moments& mo = mom_[std::size_t(t)];
    if (!mo.valid) return computeError(t);
    const auto& tr = tri_[std::size_t(t)];
    const std::size_t ch = std::size_t(image_.channels);
    double e = mo.ii;
    for (std::size_t k = 0; k < ch; ++k) {
        const double x0 = values_[std::size_t(tr[0]) * ch + k], x1 = values_[std::size_t(tr[1]) * ch + k],
                     x2 = values_[std::size_t(tr[2]) * ch + k];
        e += x0 * (mo.m[0] * x0 + 2 * (mo.m[1] * x1 + mo.m[2] * x2)) + x1 * (mo.m[3] * x1 + 2 * mo.m[4] * x2) +
             x2 * mo.m[5] * x2 - 2 * (x0 * mo.r[0][k] + x1 * mo.r[1][k] + x2 * mo.r[2][k]);
    }
    return std::max(e, 0.0);
}

void PixelMesh::refresh(int t) {
    computeMoments(t);
    err_[std::size_t(t)] = momentError(t);  // from the moments: no second pass over the pixels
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
    toPixelMap(map);
    return map;
}

void PixelMesh::toPixelMap(PixelMap& map) const {
    map.width = image_.width;
    map.height = image_.height;
    map.triangle.assign(image_.pixelCount(), -1);
    map.weights.assign(image_.pixelCount(), {0.f, 0.f, 0.f});
    forEachTriangle([&](int t) {  // each pixel belongs to one triangle: disjoint writes
        const auto& tr = tri_[std::size_t(t)];
        for (const PixelEntry pixel : pix_[std::size_t(t)]) {
            core::Point2 q;
            split_(pixel.p(), q.x(), q.y());
            const auto w = bary(pos_[tr[0]], pos_[tr[1]], pos_[tr[2]], q);
            map.triangle[pixel.p()] = t;
            map.weights[pixel.p()] = {float(w[0]), float(w[1]), float(w[2])};
        }
    });
    rebuildTrianglePixelLists(map, tri_.size());
}

}  // namespace riemesh::imaging::detail
