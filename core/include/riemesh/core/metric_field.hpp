#pragma once
/// \file metric_field.hpp
/// A Riemannian metric sampled on the nodes of a grid (docs/design.md section 1).
///
/// Between nodes the tensor entries are interpolated bilinearly (a convex combination
/// of SPD tensors is SPD). Isotropic fields are stored as tensors too: the one internal
/// form is the tensor M. A *cost* w (per unit length) gives M = w^2 Id; a *speed* W gives
/// M = W^-2 Id ("W small = front moves slowly = denser sampling").

#include "riemesh/core/grid.hpp"
#include "riemesh/core/tensor.hpp"

#include <algorithm>
#include <string>
#include <string_view>

namespace riemesh::core {

/// Which of the two conventions a scalar field uses.
enum class ScalarKind {
    Cost,   ///< w: cost per unit length, M = w^2 Id
    Speed,  ///< W = 1/w: front speed, M = W^-2 Id
};

/// "cost" or "speed".
const char* toString(ScalarKind kind);
/// The kind named "cost" or "speed"; throws InputError listing both otherwise.
ScalarKind parseScalarKind(std::string_view name);

class MetricField {
public:
    MetricField() = default;
    /// Takes ownership of the tensors; does not validate (call validate()).
    explicit MetricField(Grid2<Tensor2> tensors) : t_(std::move(tensors)) {}

    /// Euclidean metric (identity everywhere).
    static MetricField euclidean(const GridGeometry& g);
    /// The same tensor at every node.
    static MetricField constant(const GridGeometry& g, const Tensor2& m);
    /// Constant metric with unit-mesh edge length size1 along angleRad and size2 across it.
    static MetricField fromSizes(const GridGeometry& g, double size1, double size2, double angleRad);
    /// Isotropic metric from a scalar field, read as a cost or as a speed. Throws InputError
    /// naming the first node whose value is not finite and positive.
    static MetricField isotropic(const Grid2<double>& scalar, ScalarKind kind,
                                 const std::string& what = "scalar field");

    const GridGeometry& geometry() const { return t_.geometry(); }
    const Grid2<Tensor2>& tensors() const { return t_; }
    Grid2<Tensor2>& tensors() { return t_; }
    const Tensor2& node(int row, int col) const { return t_(row, col); }
    const Tensor2& node(std::size_t idx) const { return t_[idx]; }

    /// Bilinear interpolation at a physical point; points outside the node rectangle are
    /// clamped to it (use geometry().contains() to test). Inline: the optimisation steps and
    /// the refiner call it in their inner loops.
    Tensor2 at(const Point2& p) const {
        const GridGeometry& g = t_.geometry();
        const double x = std::clamp((p.x() - g.origin.x()) / g.spacing, 0.0, double(g.width - 1));
        const double y = std::clamp((p.y() - g.origin.y()) / g.spacing, 0.0, double(g.height - 1));
        const int c0 = std::min(int(x), std::max(g.width - 2, 0));
        const int r0 = std::min(int(y), std::max(g.height - 2, 0));
        const int c1 = std::min(c0 + 1, g.width - 1);
        const int r1 = std::min(r0 + 1, g.height - 1);
        const double fx = x - c0, fy = y - r0;
        const Tensor2 &a = t_(r0, c0), &b = t_(r0, c1), &c = t_(r1, c0), &d = t_(r1, c1);
        const auto mix = [fx, fy](double va, double vb, double vc, double vd) {
            return (1 - fy) * ((1 - fx) * va + fx * vb) + fy * ((1 - fx) * vc + fx * vd);
        };
        return Tensor2(mix(a.m11, b.m11, c.m11, d.m11), mix(a.m12, b.m12, c.m12, d.m12),
                       mix(a.m22, b.m22, c.m22, d.m22));
    }
    /// Metric length of the segment pq with the mid-rule of docs/design.md: sqrt(v^T ((M(p)+M(q))/2) v).
    double edgeLength(const Point2& p, const Point2& q) const;

    /// Throws InputError naming `what` and the first node that is not finite or not
    /// positive definite, with its row, column and physical position.
    void validate(const std::string& what = "metric") const;
    /// Largest anisotropy ratio over all nodes.
    double maxAnisotropy() const;

private:
    Grid2<Tensor2> t_;
};

}  // namespace riemesh::core
