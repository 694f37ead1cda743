/// \file pixel_fit.cpp
/// PixelMesh::refit: the vertex values of the editable mesh fitted again after each edit batch.
/// The least-squares normal equations (per-triangle 3 x 3 blocks of sum w_a w_b over the
/// triangle's pixels, plus the Tikhonov term of approximation.hpp) are solved by conjugate
/// gradients with a Jacobi preconditioner, started from the current values: after a batch of
/// local edits most values are already close, so a few iterations reach the tolerance where a
/// factorisation would start from scratch.

#include "pixel_mesh.hpp"

#include "parallel.hpp"

#include "riemesh/core/internal/predicates.hpp"

#include <algorithm>
#include <cmath>

namespace riemesh::imaging::detail {

namespace {

/// Relative residual at which conjugate gradients stop (per channel, 2-norm), for an exact fit
/// and for the rough refits between edit batches (the next batch moves the values again).
constexpr double kTolerance = 1e-7, kRoughTolerance = 1e-5;
constexpr int kMaxIterations = 1000;

/// Symmetric 3 x 3 block of one triangle: m00 m01 m02 m11 m12 m22.
using Block = std::array<double, 6>;

/// y = A x for one channel (x, y strided by `ch`, channel k).
void multiply(const std::vector<std::array<int, 3>>& tri, const std::vector<Block>& blocks, double lambda,
              const std::vector<double>& x, std::vector<double>& y) {
    for (std::size_t i = 0; i < x.size(); ++i) y[i] = lambda * x[i];
    for (std::size_t t = 0; t < tri.size(); ++t) {
        const Block& m = blocks[t];
        const auto& v = tri[t];
        const double x0 = x[std::size_t(v[0])], x1 = x[std::size_t(v[1])], x2 = x[std::size_t(v[2])];
        y[std::size_t(v[0])] += m[0] * x0 + m[1] * x1 + m[2] * x2;
        y[std::size_t(v[1])] += m[1] * x0 + m[3] * x1 + m[4] * x2;
        y[std::size_t(v[2])] += m[2] * x0 + m[4] * x1 + m[5] * x2;
    }
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
    return s;
}

/// Preconditioned conjugate gradients for A x = b from the given x.
void conjugateGradients(const std::vector<std::array<int, 3>>& tri, const std::vector<Block>& blocks, double lambda,
                        const std::vector<double>& diag, const std::vector<double>& b, std::vector<double>& x,
                        double tolerance) {
    const std::size_t n = x.size();
    std::vector<double> r(n), z(n), p(n), q(n);
    multiply(tri, blocks, lambda, x, q);
    for (std::size_t i = 0; i < n; ++i) r[i] = b[i] - q[i];
    const double stop = tolerance * tolerance * std::max(dot(b, b), 1e-300);
    for (std::size_t i = 0; i < n; ++i) z[i] = r[i] / diag[i];
    p = z;
    double rz = dot(r, z);
    for (int it = 0; it < kMaxIterations && dot(r, r) > stop; ++it) {
        multiply(tri, blocks, lambda, p, q);
        const double pq = dot(p, q);
        if (!(pq > 0)) break;
        const double alpha = rz / pq;
        for (std::size_t i = 0; i < n; ++i) x[i] += alpha * p[i], r[i] -= alpha * q[i];
        for (std::size_t i = 0; i < n; ++i) z[i] = r[i] / diag[i];
        const double rzNext = dot(r, z);
        const double beta = rzNext / rz;
        rz = rzNext;
        for (std::size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
    }
}

}  // namespace

void PixelMesh::leastSquares(double regularisation, bool rough) {
    const std::size_t nv = pos_.size(), ch = std::size_t(image_.channels);
    std::vector<Block> blocks(tri_.size(), Block{});
    std::vector<double> rhs(nv * ch, 0.0), diag(nv, 0.0);
    for (std::size_t t = 0; t < tri_.size(); ++t) {
        const Moments& mo = mom_[t];
        if (pix_[t].empty() || !mo.valid) continue;
        const auto& tr = tri_[t];
        std::copy(std::begin(mo.m), std::end(mo.m), blocks[t].begin());
        diag[std::size_t(tr[0])] += mo.m[0], diag[std::size_t(tr[1])] += mo.m[3], diag[std::size_t(tr[2])] += mo.m[5];
        for (int j = 0; j < 3; ++j)
            for (std::size_t k = 0; k < ch; ++k) rhs[std::size_t(tr[j]) * ch + k] += mo.r[j][k];
    }
    double diagSum = 0;
    for (double x : diag) diagSum += x;
    const double meanDiag = nv > 0 ? std::max(diagSum / double(nv), 1e-12) : 1.0;
    const double lambda = std::max(regularisation, 1e-12) * meanDiag;
    for (double& x : diag) x += lambda;
    std::vector<double> b(nv), x(nv);
    for (std::size_t k = 0; k < ch; ++k) {
        for (std::size_t v = 0; v < nv; ++v) {
            b[v] = rhs[v * ch + k] + lambda * sampleBilinear(image_, pos_[v].x(), pos_[v].y(), int(k));
            x[v] = values_[v * ch + k];
        }
        conjugateGradients(tri_, blocks, lambda, diag, b, x, rough ? kRoughTolerance : kTolerance);
        for (std::size_t v = 0; v < nv; ++v) values_[v * ch + k] = x[v];
    }
}

double PixelMesh::refit(const FitOptions& fit, bool rough) {
    const std::size_t ch = std::size_t(image_.channels);
    if (fit.method == FitMethod::LeastSquares) {
        leastSquares(fit.regularisation, rough);
    } else {
        for (std::size_t v = 0; v < pos_.size(); ++v)
            for (std::size_t k = 0; k < ch; ++k)
                values_[v * ch + k] = sampleBilinear(image_, pos_[v].x(), pos_[v].y(), int(k));
    }
    forEachTriangle([&](int t) { err_[std::size_t(t)] = momentError(t); });
    const std::size_t n = coveredPixels();
    return n ? totalError() / double(n * ch) : 0.0;
}

}  // namespace riemesh::imaging::detail
