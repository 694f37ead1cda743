/// \file pixel_relocate.cpp
/// PixelMesh's vertex relocation (pixel_mesh.hpp): a trial move of a vertex is evaluated from the
/// star triangles' pixel moments, with only the pixels that change triangle summed one by one.
/// Those pixels lie in the triangles swept by the moving vertex's edges (the old position, the
/// new one and a link vertex), so they are found by rasterising these thin triangles and looking
/// each pixel's triangle up in the per-pixel owner array, instead of testing every star pixel.

#include "pixel_mesh.hpp"

#include "riemesh/core/internal/predicates.hpp"
#include "riemesh/imaging/approximation.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace riemesh::imaging::detail {

namespace {
/// How far outside a swept triangle a pixel centre is still looked at, pixels: far above the
/// barycentric tolerance, so that pixels on an edge are never missed.
constexpr double kSweptMarginPx = 1e-3;
/// ceil and floor of x into an int (|x| < 2^31), without a library call.
inline int ceilInt(double x) {
    const int i = int(x);  // towards zero
    return i + (double(i) < x);
}
inline int floorInt(double x) {
    const int i = int(x);
    return i - (double(i) > x);
}
}  // namespace

void PixelMesh::nextStamp() {
    if (stamp_ > std::numeric_limits<std::uint32_t>::max() - 256) {
        std::fill(mark_.begin(), mark_.end(), 0u);
        stamp_ = 0;
    }
    stamp_ += 128;
}

template <class F>
void PixelMesh::forEachPixelNear(const core::Point2& a, const core::Point2& b, const core::Point2& c, double margin,
                                 F&& fn) const {
    // scanlines: corners sorted by y, the long edge lo -> hi against the two short ones; a row
    // takes the edges' crossings of its line and the corners within `margin` of it
    const core::Point2 *lo = &a, *mid = &b, *hi = &c;
    if (mid->y() < lo->y()) std::swap(lo, mid);
    if (hi->y() < mid->y()) std::swap(mid, hi);
    if (mid->y() < lo->y()) std::swap(lo, mid);
    const int r0 = std::max(0, ceilInt(lo->y() - margin));
    const int r1 = std::min(image_.height - 1, floorInt(hi->y() + margin));
    auto slope = [](const core::Point2* P, const core::Point2* Q) {
        return Q->y() > P->y() ? (Q->x() - P->x()) / (Q->y() - P->y()) : 0.0;
    };
    const double kLong = slope(lo, hi), kUpper = slope(lo, mid), kLower = slope(mid, hi);
    for (int row = r0; row <= r1; ++row) {
        const double y = row;
        const double yl = std::clamp(y, lo->y(), hi->y());
        double x0 = lo->x() + (yl - lo->y()) * kLong;
        double x1 = yl < mid->y() ? lo->x() + (yl - lo->y()) * kUpper : mid->x() + (yl - mid->y()) * kLower;
        if (x1 < x0) std::swap(x0, x1);
        if (std::abs(mid->y() - y) <= margin) x0 = std::min(x0, mid->x()), x1 = std::max(x1, mid->x());
        const int c0 = std::max(0, ceilInt(x0 - margin));
        const int c1 = std::min(image_.width - 1, floorInt(x1 + margin));
        const std::uint32_t base = std::uint32_t(row) * std::uint32_t(image_.width);
        for (int col = c0; col <= c1; ++col) fn(base + std::uint32_t(col), double(col), y);
    }
}

void PixelMesh::buildStars() {
    ++edits_;
    trial_.v = -1;
    starStart_.assign(pos_.size() + 1, 0);
    for (const auto& tr : tri_)
        for (int v : tr) ++starStart_[std::size_t(v) + 1];
    for (std::size_t v = 0; v < pos_.size(); ++v) starStart_[v + 1] += starStart_[v];
    star_.assign(starStart_.back(), 0);
    starSlot_.assign(tri_.size(), -1);
    std::vector<std::uint32_t> fill(starStart_.begin(), starStart_.end() - 1);
    for (std::size_t t = 0; t < tri_.size(); ++t)
        for (int v : tri_[t]) star_[fill[std::size_t(v)]++] = std::uint32_t(t);
}

inline int PixelMesh::starOwner(const StarAffine* af, int n, int i, double x, double y, double& wv) {
    auto minWeight = [&](int j, double& w) {
        const StarAffine& A = af[j];
        const double w0 = A.w[0][0] + A.w[0][1] * x + A.w[0][2] * y, w1 = A.w[1][0] + A.w[1][1] * x + A.w[1][2] * y;
        const double w2 = 1 - w0 - w1;
        w = A.iv == 0 ? w0 : A.iv == 1 ? w1 : w2;
        return std::min({w0, w1, w2});
    };
    // a pixel most likely stays in its triangle: test that one first
    int o = i;
    double best = minWeight(i, wv);
    if (best >= -kInsideTolerance) return o;
    for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        double wj;
        const double m = minWeight(j, wj);
        if (m > best) best = m, o = j, wv = wj;
        if (m >= -kInsideTolerance) break;
    }
    if (o != i) minWeight(o, wv);
    return o;
}

double PixelMesh::starErrorAt(int v, core::Point2 q, double minDoubleArea, bool interpolate, bool commit) {
    const std::uint32_t* s = star_.data() + starStart_[std::size_t(v)];
    const int n = int(starStart_[std::size_t(v) + 1] - starStart_[std::size_t(v)]);
    if (n == 0 || n > 64) return std::numeric_limits<double>::infinity();
    const std::size_t ch = std::size_t(image_.channels);
    if (commit && trial_.v == v && trial_.q == q) return commitTrial(v, q, interpolate);
    trial_.v = -1;
    const core::Point2 old = pos_[std::size_t(v)];
    pos_[std::size_t(v)] = q;
    for (int i = 0; i < n; ++i) {
        const auto& tr = tri_[s[i]];
        if (core::orient2d(pos_[tr[0]], pos_[tr[1]], pos_[tr[2]]) < minDoubleArea) {
            pos_[std::size_t(v)] = old;
            return std::numeric_limits<double>::infinity();
        }
    }
    double oldValues[4] = {0, 0, 0, 0};
    for (std::size_t k = 0; k < ch; ++k) {
        oldValues[k] = values_[std::size_t(v) * ch + k];
        if (interpolate) values_[std::size_t(v) * ch + k] = sampleBilinear(image_, q.x(), q.y(), int(k));
    }
    StarAffine af[64];
    for (int i = 0; i < n; ++i) {
        const auto& tr = tri_[s[i]];
        const core::Point2 &a = pos_[tr[0]], &b = pos_[tr[1]], &c = pos_[tr[2]];
        const double d = core::orient2d(a, b, c);
        StarAffine& A = af[i];
        A.w[1][1] = (c.y() - a.y()) / d, A.w[1][2] = -(c.x() - a.x()) / d;
        A.w[2][1] = -(b.y() - a.y()) / d, A.w[2][2] = (b.x() - a.x()) / d;
        for (int j = 1; j < 3; ++j) A.w[j][0] = -(a.x() * A.w[j][1] + a.y() * A.w[j][2]);
        for (int j = 0; j < 3; ++j) A.w[0][j] = (j == 0 ? 1.0 : 0.0) - A.w[1][j] - A.w[2][j];
        plane(int(s[i]), A.f);
        A.iv = tr[0] == v ? 0 : tr[1] == v ? 1 : 2;
    }
    double see = 0, sww = 0, swe[4] = {0, 0, 0, 0};
    trialFromMoments_ = movedStarSums(v, old, n, s, af, see, sww, swe);
    trial_.from = old;
    if (!trialFromMoments_) {
        scratchPix_.clear();
        scratchOwner_.clear();
        for (int i = 0; i < n; ++i) {
            for (const PixelEntry pixel : pix_[s[i]]) {
                double x, y;
                split_(pixel.p(), x, y);
                double wv = 0;
                const int o = starOwner(af, n, i, x, y, wv);
                scratchPix_.push(pixel);
                scratchOwner_.push_back(int(s[o]));
                sww += wv * wv;
                const StarAffine& A = af[o];
                for (std::size_t k = 0; k < ch; ++k) {
                    const double e = A.f[k][0] + A.f[k][1] * x + A.f[k][2] * y - pixel.v(k);
                    see += e * e;
                    swe[k] += wv * e;
                }
            }
        }
    }
    const bool shift = !interpolate && sww > 1e-12;  // closed-form optimal change of v's values
    double err = see;
    if (shift)
        for (std::size_t k = 0; k < ch; ++k) err -= swe[k] * swe[k] / sww;
    pos_[std::size_t(v)] = old;
    for (std::size_t k = 0; k < ch; ++k) {
        values_[std::size_t(v) * ch + k] = oldValues[k];
        trial_.shift[k] = shift ? swe[k] / sww : 0.0;
    }
    trial_.v = v, trial_.q = q, trial_.error = err;
    return commit ? commitTrial(v, q, interpolate) : err;
}

void PixelMesh::rawMomentsAbout(int v, core::Point2 p, int n, const std::uint32_t* s, RawMoments* raw) const {
    const std::size_t ch = std::size_t(image_.channels);
    for (int i = 0; i < n; ++i) {
        const Moments& mo = mom_[s[i]];
        const auto& tr = tri_[s[i]];
        double A[3][3];
        for (int j = 0; j < 3; ++j) {
            const core::Point2 c = tr[j] == v ? p : pos_[tr[j]];
            A[0][j] = 1, A[1][j] = c.x() - p.x(), A[2][j] = c.y() - p.y();
        }
        const double mb[3][3] = {{mo.m[0], mo.m[1], mo.m[2]}, {mo.m[1], mo.m[3], mo.m[4]}, {mo.m[2], mo.m[4], mo.m[5]}};
        RawMoments& R = raw[i];
        for (int a = 0; a < 3; ++a) {
            double am[3];
            for (int j = 0; j < 3; ++j) am[j] = A[a][0] * mb[0][j] + A[a][1] * mb[1][j] + A[a][2] * mb[2][j];
            for (int b = 0; b < 3; ++b) R.m[a][b] = am[0] * A[b][0] + am[1] * A[b][1] + am[2] * A[b][2];
            for (std::size_t k = 0; k < ch; ++k)
                R.r[k][a] = A[a][0] * mo.r[0][k] + A[a][1] * mo.r[1][k] + A[a][2] * mo.r[2][k];
        }
        R.ii = mo.ii;
    }
}

bool PixelMesh::movedStarSums(int v, core::Point2 p, int n, const std::uint32_t* s, const StarAffine* af, double& see,
                              double& sww, double* swe) {
    for (int i = 0; i < n; ++i)
        if (!mom_[s[i]].valid) return false;
    const std::size_t ch = std::size_t(image_.channels);
    // moments of each star triangle's current pixels in the basis (1, x - p.x, y - p.y): the
    // barycentric ones mapped by the corners (phi = sum_j w_j phi(corner j))
    // (the same for every trial of one relocateVertex call: kept until the next edit)
    RawMoments* raw = trialRaw_;
    if (rawBaseV_ == v && rawBaseEdits_ == edits_) {
        std::copy_n(rawBase_, n, raw);
    } else {
        rawMomentsAbout(v, p, n, s, rawBase_);
        std::copy_n(rawBase_, n, raw);
        rawBaseV_ = v, rawBaseEdits_ = edits_;
    }
    // the pixels that change triangle move their sums (and are kept for a commit): they lie in
    // the triangles swept by v's edges, (p, q, u) for the link vertices u
    nextStamp();
    int link[130];
    int links = 0;
    for (int i = 0; i < n; ++i)
        for (int u : tri_[s[i]])
            if (u != v && std::find(link, link + links, u) == link + links) link[links++] = u;
    const core::Point2 q = pos_[std::size_t(v)];
    const std::uint32_t stamp = stamp_;
    for (int i = 0; i < n; ++i) starSlot_[s[i]] = std::int8_t(i);
    trialLeavers_ = 0;
    for (int l = 0; l < links; ++l)
        forEachPixelNear(
            p, q, pos_[std::size_t(link[l])], kSweptMarginPx, [&](std::uint32_t pixel, double x, double y) {
                if (mark_[pixel] >= stamp) return;  // seen in this trial
                mark_[pixel] = stamp;
                const std::int32_t t = ownerOf_[pixel];
                if (t < 0) return;
                const int i = starSlot_[std::size_t(t)];
                if (i < 0) return;
                const double(&w)[3][3] = af[i].w;
                // the test starOwner starts with, inlined: most pixels stay
                const double w0 = w[0][0] + w[0][1] * x + w[0][2] * y, w1 = w[1][0] + w[1][1] * x + w[1][2] * y;
                if (std::min({w0, w1, 1 - w0 - w1}) >= -kInsideTolerance) return;
                double wv;
                const int o = starOwner(af, n, i, x, y, wv);
                if (o == i) return;
                mark_[pixel] = stamp + 1 + std::uint32_t(o);
                trialLeavers_ |= std::uint64_t(1) << i;
                const float* value = &image_.data[std::size_t(pixel) * ch];
                const double px = x - p.x(), py = y - p.y();  // phi = (1, px, py)
                const double pp[6] = {1, px, py, px * px, px * py, py * py};
                RawMoments &from = raw[i], &to = raw[o];
                double* mf = &from.m[0][0];
                double* mt = &to.m[0][0];
                constexpr int kUpper[6] = {0, 1, 2, 4, 5, 8};  // m's upper triangle (mirrored below)
                for (int j = 0; j < 6; ++j) mf[kUpper[j]] -= pp[j], mt[kUpper[j]] += pp[j];
                for (std::size_t k = 0; k < ch; ++k) {
                    const double val = value[k], vx = val * px, vy = val * py, vv = val * val;
                    from.r[k][0] -= val, from.r[k][1] -= vx, from.r[k][2] -= vy, from.ii -= vv;
                    to.r[k][0] += val, to.r[k][1] += vx, to.r[k][2] += vy, to.ii += vv;
                }
            });
    for (int i = 0; i < n; ++i) {
        starSlot_[s[i]] = -1;
        for (int a = 1; a < 3; ++a)
            for (int b = 0; b < a; ++b) raw[i].m[a][b] = raw[i].m[b][a];
    }
    // the sums from the moments, with the affine functions re-expressed about p
    auto local = [&](const double* g, double* out) {
        out[0] = g[0] + g[1] * p.x() + g[2] * p.y(), out[1] = g[1], out[2] = g[2];
    };
    auto form = [](const double(*m)[3], const double* a, const double* b) {
        double sum = 0;
        for (int i = 0; i < 3; ++i) sum += a[i] * (m[i][0] * b[0] + m[i][1] * b[1] + m[i][2] * b[2]);
        return sum;
    };
    for (int i = 0; i < n; ++i) {
        const RawMoments& R = raw[i];
        double w[3];
        local(af[i].w[af[i].iv], w);
        sww += form(R.m, w, w);
        see += R.ii;
        for (std::size_t k = 0; k < ch; ++k) {
            double f[3];
            local(af[i].f[k], f);
            const double fr = f[0] * R.r[k][0] + f[1] * R.r[k][1] + f[2] * R.r[k][2];
            see += form(R.m, f, f) - 2 * fr;
            swe[k] += form(R.m, w, f) - (w[0] * R.r[k][0] + w[1] * R.r[k][1] + w[2] * R.r[k][2]);
        }
    }
    return true;
}

double PixelMesh::commitTrial(int v, core::Point2 q, bool interpolate) {
    ++edits_;
    const std::uint32_t* s = star_.data() + starStart_[std::size_t(v)];
    const int n = int(starStart_[std::size_t(v) + 1] - starStart_[std::size_t(v)]);
    const std::size_t ch = std::size_t(image_.channels);
    pos_[std::size_t(v)] = q;
    for (std::size_t k = 0; k < ch; ++k)
        values_[std::size_t(v) * ch + k] = interpolate ? sampleBilinear(image_, q.x(), q.y(), int(k))
                                                       : values_[std::size_t(v) * ch + k] - trial_.shift[k];
    if (trialFromMoments_) {
        // the leavers (marked by the trial) go in star order, each triangle's in its list order
        const std::uint32_t stamp = stamp_;
        scratchPix_.clear();
        scratchOwner_.clear();
        for (int i = 0; i < n; ++i)
            if (trialLeavers_ >> i & 1)
                pix_[s[i]].keepIf([&](PixelEntry pixel) {
                    const std::uint32_t m = mark_[pixel.p()];
                    if (m <= stamp || m > stamp + 64) return true;
                    scratchPix_.push(pixel);
                    scratchOwner_.push_back(int(s[m - stamp - 1]));
                    return false;
                });
        std::size_t j = 0;
        for (const PixelEntry pixel : scratchPix_) {
            const int to = scratchOwner_[j++];
            pix_[std::size_t(to)].push(pixel);
            ownerOf_[pixel.p()] = to;
        }
        // the new moments from the trial's, without a pass over the pixels
        for (int i = 0; i < n; ++i) {
            momentsFromRaw(int(s[i]), trialRaw_[i], trial_.from);
            err_[s[i]] = momentError(int(s[i]));
        }
    } else {
        for (int i = 0; i < n; ++i) pix_[s[i]].clear();
        std::size_t i = 0;
        for (const PixelEntry pixel : scratchPix_) {
            const int to = scratchOwner_[i++];
            pix_[std::size_t(to)].push(pixel);
            ownerOf_[pixel.p()] = to;
        }
        for (int i = 0; i < n; ++i) refresh(int(s[i]));
    }
    trial_.v = -1;
    return trial_.error;
}

core::Point2 PixelMesh::starGradient(int v, double& error) const {
    const std::size_t ch = std::size_t(image_.channels);
    double gx = 0, gy = 0;
    error = 0;
    for (std::uint32_t i = starStart_[std::size_t(v)]; i < starStart_[std::size_t(v) + 1]; ++i) {
        const auto& tr = tri_[star_[i]];
        const core::Point2 &a = pos_[tr[0]], &b = pos_[tr[1]], &c = pos_[tr[2]];
        const double d = core::orient2d(a, b, c);
        error += err_[star_[i]];
        if (!(d > 0)) continue;
        const int iv = tr[0] == v ? 0 : tr[1] == v ? 1 : 2;
        const Moments& mo = mom_[star_[i]];
        const double mrow[3][3] = {
            {mo.m[0], mo.m[1], mo.m[2]}, {mo.m[1], mo.m[3], mo.m[4]}, {mo.m[2], mo.m[4], mo.m[5]}};
        for (std::size_t k = 0; k < ch; ++k) {
            const double fa = values_[std::size_t(tr[0]) * ch + k], fb = values_[std::size_t(tr[1]) * ch + k],
                         fc = values_[std::size_t(tr[2]) * ch + k];
            // gradient of the linear function on the triangle
            const double fx = ((fb - fa) * (c.y() - a.y()) - (fc - fa) * (b.y() - a.y())) / d;
            const double fy = ((fc - fa) * (b.x() - a.x()) - (fb - fa) * (c.x() - a.x())) / d;
            // sum over the pixels of e * w_v (d f(p) / d v = -w_v(p) grad f), from the moments
            const double se = mrow[iv][0] * fa + mrow[iv][1] * fb + mrow[iv][2] * fc - mo.r[iv][k];
            gx -= 2 * se * fx;
            gy -= 2 * se * fy;
        }
    }
    return {gx, gy};
}

void PixelMesh::momentsFromRaw(int t, const RawMoments& R, core::Point2 origin) {
    // phi = (1, x - origin) = A w with the corners as A's columns, so w = A^-1 phi
    const auto& tr = tri_[std::size_t(t)];
    double A[3][3];
    for (int j = 0; j < 3; ++j) {
        const core::Point2& c = pos_[tr[j]];
        A[0][j] = 1, A[1][j] = c.x() - origin.x(), A[2][j] = c.y() - origin.y();
    }
    const Eigen::Matrix3d B = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(&A[0][0]).inverse();
    const Eigen::Matrix3d M = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(&R.m[0][0]);
    const Eigen::Matrix3d mb = B * M * B.transpose();
    Moments& mo = mom_[std::size_t(t)];
    mo = Moments{};
    mo.valid = true;
    mo.m[0] = mb(0, 0), mo.m[1] = mb(0, 1), mo.m[2] = mb(0, 2), mo.m[3] = mb(1, 1), mo.m[4] = mb(1, 2),
    mo.m[5] = mb(2, 2);
    for (std::size_t k = 0; k < std::size_t(image_.channels); ++k) {
        const Eigen::Vector3d r = B * Eigen::Vector3d(R.r[k][0], R.r[k][1], R.r[k][2]);
        for (int a = 0; a < 3; ++a) mo.r[a][k] = r[a];
    }
    mo.ii = R.ii;
}

double PixelMesh::relocateVertex(int v, double maxStepPx, double minGain, double minDoubleArea, bool interpolate) {
    const core::Point2 p = pos_[std::size_t(v)];
    const double W = image_.width - 1, H = image_.height - 1;
    const bool onX = p.x() <= 0 || p.x() >= W, onY = p.y() <= 0 || p.y() >= H;
    if (onX && onY) return 0;  // corner
    double before = 0;
    core::Point2 g = starGradient(v, before);
    if (onX) g.x() = 0;
    if (onY) g.y() = 0;
    const double gn = std::hypot(g.x(), g.y());
    if (!(gn > 0)) return 0;
    double shortest2 = 1e300;  // squared
    for (std::uint32_t i = starStart_[std::size_t(v)]; i < starStart_[std::size_t(v) + 1]; ++i)
        for (int u : tri_[star_[i]])
            if (u != v) shortest2 = std::min(shortest2, (pos_[u] - p).squaredNorm());
    double step = std::min(maxStepPx, 0.3 * std::sqrt(shortest2));
    if (step * gn <= minGain) return 0;  // even the first-order decrease of the longest step is below the gain floor
    for (int trial = 0; trial < 3; ++trial, step *= 0.5) {
        const core::Point2 q(p.x() - step * g.x() / gn, p.y() - step * g.y() / gn);
        const double after = starErrorAt(v, q, minDoubleArea, interpolate, false);
        if (before - after > minGain) {
            starErrorAt(v, q, minDoubleArea, interpolate, true);
            return before - after;
        }
    }
    return 0;
}

void PixelMesh::markStar(int v, std::vector<char>& flags) const {
    for (std::uint32_t i = starStart_[std::size_t(v)]; i < starStart_[std::size_t(v) + 1]; ++i)
        for (int u : tri_[star_[i]]) flags[std::size_t(u)] = 1;
}

}  // namespace riemesh::imaging::detail
