#include "riemesh/core/metric_field.hpp"

#include "riemesh/core/enum_names.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace riemesh::core {

namespace {
constexpr EnumName<ScalarKind> kScalarKindNames[] = {{ScalarKind::Cost, "cost"}, {ScalarKind::Speed, "speed"}};
}  // namespace

const char* toString(ScalarKind kind) { return nameOf(kind, kScalarKindNames); }

ScalarKind parseScalarKind(std::string_view name) { return parseName(name, kScalarKindNames, "scalar kind"); }

MetricField MetricField::euclidean(const GridGeometry& g) { return constant(g, Tensor2::identity()); }

MetricField MetricField::constant(const GridGeometry& g, const Tensor2& m) {
    g.validate("metric grid");
    if (!m.isSPD()) throw InputError("constant metric: tensor is not positive definite");
    return MetricField(Grid2<Tensor2>(g, m));
}

MetricField MetricField::fromSizes(const GridGeometry& g, double size1, double size2, double angleRad) {
    return constant(g, Tensor2::fromSizes(size1, size2, angleRad));
}

MetricField MetricField::isotropic(const Grid2<double>& scalar, ScalarKind kind, const std::string& what) {
    const GridGeometry& g = scalar.geometry();
    g.validate(what);
    Grid2<Tensor2> t(g);
    for (std::size_t i = 0; i < scalar.size(); ++i) {
        const double v = scalar[i];
        if (!(v > 0) || !std::isfinite(v)) {
            std::ostringstream os;
            os << what << ": node (row " << g.rowOf(i) << ", col " << g.colOf(i) << ") has "
               << (kind == ScalarKind::Cost ? "cost " : "speed ") << v << "; it must be positive and finite";
            throw InputError(os.str());
        }
        t[i] = Tensor2::isotropic(kind == ScalarKind::Cost ? v : 1.0 / v);
    }
    return MetricField(std::move(t));
}

double MetricField::edgeLength(const Point2& p, const Point2& q) const {
    const Tensor2 m = 0.5 * (at(p) + at(q));
    return m.norm(q - p);
}

void MetricField::validate(const std::string& what) const {
    const GridGeometry& g = geometry();
    g.validate(what);
    if (t_.size() != g.size()) throw InputError(what + ": tensor count does not match the grid");
    for (std::size_t i = 0; i < t_.size(); ++i) {
        const Tensor2& m = t_[i];
        if (m.isSPD()) continue;
        const Point2 p = g.position(i);
        std::ostringstream os;
        os << what << ": node (row " << g.rowOf(i) << ", col " << g.colOf(i) << ") at (" << p.x() << ", " << p.y()
           << ") has tensor (m11 " << m.m11 << ", m12 " << m.m12 << ", m22 " << m.m22 << "), which is "
           << (m.isFinite() ? "not positive definite" : "not finite");
        throw InputError(os.str());
    }
}

double MetricField::maxAnisotropy() const {
    double r = 1;
    for (const Tensor2& m : t_.data()) r = std::max(r, m.anisotropy());
    return r;
}

}  // namespace riemesh::core
