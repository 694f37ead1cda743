#include "riemesh/core/tensor.hpp"

#include "riemesh/core/error.hpp"

#include <cmath>
#include <string>

namespace riemesh::core {

Tensor2 Tensor2::fromEigen(double l1, double l2, double angleRad) {
    const double c = std::cos(angleRad), s = std::sin(angleRad);
    // R diag(l1, l2) R^T with R = [e1 e2], e1 = (c, s), e2 = (-s, c).
    return {l1 * c * c + l2 * s * s, (l1 - l2) * c * s, l1 * s * s + l2 * c * c};
}

Tensor2 Tensor2::fromSizes(double size1, double size2, double angleRad) {
    if (!(size1 > 0) || !(size2 > 0) || !std::isfinite(size1) || !std::isfinite(size2))
        throw InputError("metric sizes must be positive and finite, got " + std::to_string(size1) + " and " +
                         std::to_string(size2));
    return fromEigen(1.0 / (size1 * size1), 1.0 / (size2 * size2), angleRad);
}

bool Tensor2::isFinite() const { return std::isfinite(m11) && std::isfinite(m12) && std::isfinite(m22); }

bool Tensor2::isSPD() const {
    if (!isFinite() || !(m11 > 0) || !(m22 > 0)) return false;
    // det > 0 with a tolerance relative to the scale, so rounding of a huge ratio is not "SPD".
    return det() > 1e-14 * m11 * m22;
}

double Tensor2::norm(const Point2& v) const {
    const double q = quad(v);
    return q > 0 ? std::sqrt(q) : 0.0;
}

TensorEigen Tensor2::eigen() const {
    TensorEigen r;
    const double half = 0.5 * (m11 + m22);
    const double diff = 0.5 * (m11 - m22);
    const double rad = std::hypot(diff, m12);
    r.l1 = half - rad;
    r.l2 = half + rad;
    // Eigenvector of the larger eigenvalue has angle phi = atan2(2 m12, m11 - m22) / 2.
    const double phi2 = 0.5 * std::atan2(2 * m12, m11 - m22);
    double a = phi2 + M_PI / 2;  // e1 is orthogonal to e2
    if (a > M_PI / 2) a -= M_PI;
    r.angleRad = a;
    r.e1 = {std::cos(a), std::sin(a)};
    r.e2 = {-r.e1.y(), r.e1.x()};
    return r;
}

double Tensor2::anisotropy() const {
    const TensorEigen e = eigen();
    if (!(e.l1 > 0)) throw InputError("anisotropy of a tensor that is not positive definite");
    return std::sqrt(e.l2 / e.l1);
}

Tensor2 Tensor2::inverse() const {
    const double d = det();
    if (!(std::abs(d) > 0) || !std::isfinite(d)) throw InputError("inverse of a singular tensor");
    return {m22 / d, -m12 / d, m11 / d};
}

Tensor2 Tensor2::sqrt() const {
    // For SPD M: sqrt(M) = (M + sqrt(det) I) / sqrt(trace + 2 sqrt(det)).
    if (!isSPD()) throw InputError("square root of a tensor that is not positive definite");
    const double s = std::sqrt(det());
    const double t = std::sqrt(trace() + 2 * s);
    return {(m11 + s) / t, m12 / t, (m22 + s) / t};
}

}  // namespace riemesh::core
