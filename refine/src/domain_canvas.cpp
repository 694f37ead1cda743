#include "riemesh/refine/domain_canvas.hpp"

#include "riemesh/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace riemesh::refine {

using core::GridGeometry;
using core::InputError;
using core::Point2;
using core::Tensor2;

namespace {

std::string boxText(const Point2& lo, const Point2& hi) {
    std::ostringstream os;
    os << "[" << lo.x() << ", " << hi.x() << "] x [" << lo.y() << ", " << hi.y() << "]";
    return os.str();
}

double chooseSpacing(const core::Domain& domain, const core::MetricField* metric, const CanvasOptions& o, double extent,
                     double width, double height) {
    if (o.spacing > 0) return o.spacing;
    double h = extent / std::max(o.minNodesPerSide, 2);
    h = std::min(h, 0.5 * domain.shortestSegment().second);
    if (o.targetEdge > 0) {
        double lmax = 1;
        if (metric) {
            lmax = 0;
            for (const Tensor2& t : metric->tensors().data()) lmax = std::max(lmax, t.eigen().l2);
        }
        h = std::min(h, o.targetEdge / std::sqrt(lmax) / std::max(o.nodesPerEdge, 1.0));
    }
    // Enlarge until the grid fits the node cap.
    const auto nodes = [&](double s) { return (width / s + 5) * (height / s + 5); };
    while (nodes(h) > double(o.maxNodes)) h *= 1.05;
    return h;
}

/// Marks nodes within one spacing of a boundary segment.
void markBand(const core::Domain& domain, core::Grid2<std::uint8_t>& mask) {
    const GridGeometry& g = mask.geometry();
    for (const auto& s : domain.segments()) {
        const Point2 a = g.toGrid(domain.vertices()[std::size_t(s.a)]);
        const Point2 b = g.toGrid(domain.vertices()[std::size_t(s.b)]);
        const int c0 = std::max(0, int(std::floor(std::min(a.x(), b.x()))) - 1);
        const int c1 = std::min(g.width - 1, int(std::ceil(std::max(a.x(), b.x()))) + 1);
        const int r0 = std::max(0, int(std::floor(std::min(a.y(), b.y()))) - 1);
        const int r1 = std::min(g.height - 1, int(std::ceil(std::max(a.y(), b.y()))) + 1);
        const Point2 d = b - a;
        const double len2 = std::max(d.squaredNorm(), 1e-300);
        for (int r = r0; r <= r1; ++r)
            for (int c = c0; c <= c1; ++c) {
                const Point2 p(c, r);
                const double t = std::clamp((p - a).dot(d) / len2, 0.0, 1.0);
                if ((a + t * d - p).squaredNorm() <= 1.0 + 1e-9) mask(r, c) = 1;
            }
    }
}

}  // namespace

void requireMetricCovers(const core::Domain& domain, const core::MetricField& metric) {
    const core::Box2 box = domain.bounds();
    const GridGeometry& mg = metric.geometry();
    if (!mg.contains(box.min) || !mg.contains(box.max))
        throw InputError("metric grid " + boxText(mg.minCorner(), mg.maxCorner()) + " does not cover the domain " +
                         boxText(box.min, box.max));
}

DomainCanvas makeDomainCanvas(const core::Domain& domain, const core::MetricField* metric, const CanvasOptions& o) {
    const core::Box2 box = domain.bounds();
    if (metric) requireMetricCovers(domain, *metric);
    const double width = box.max.x() - box.min.x(), height = box.max.y() - box.min.y();
    const double extent = std::max(width, height);
    const double h = chooseSpacing(domain, metric, o, extent, width, height);
    GridGeometry g;
    g.spacing = h;
    g.origin = box.min - Point2(2 * h, 2 * h);
    g.width = int(std::ceil(width / h)) + 5;
    g.height = int(std::ceil(height / h)) + 5;
    if (g.size() > o.maxNodes)
        throw InputError("canvas of " + std::to_string(g.width) + " x " + std::to_string(g.height) +
                         " nodes exceeds the limit of " + std::to_string(o.maxNodes) + " nodes");
    DomainCanvas cv;
    if (metric) {
        core::Grid2<Tensor2> t(g);
        for (int r = 0; r < g.height; ++r)
            for (int c = 0; c < g.width; ++c) t(r, c) = metric->at(g.position(r, c));
        cv.metric = core::MetricField(std::move(t));
    } else {
        cv.metric = core::MetricField::euclidean(g);
    }
    cv.metric.validate("metric on the canvas");
    cv.inside = domain.rasterize(g);
    cv.mask = cv.inside;
    markBand(domain, cv.mask);
    const auto& data = cv.metric.tensors().data();
    double s11 = 0, s12 = 0, s22 = 0, n = 0;
    cv.maxEigenvalue = 0;
    for (std::size_t k = 0; k < data.size(); ++k) {
        if (!(data[k] == data[0])) cv.constantMetric = false;
        if (cv.inside[k]) s11 += data[k].m11, s12 += data[k].m12, s22 += data[k].m22, n += 1;
    }
    for (const Tensor2& t : data) cv.maxEigenvalue = std::max(cv.maxEigenvalue, t.eigen().l2);
    cv.meanTensor = n > 0 ? Tensor2(s11 / n, s12 / n, s22 / n) : data[0];
    if (cv.constantMetric) cv.meanTensor = data[0];
    return cv;
}

double interpolateDistance(const core::Grid2<double>& U, const core::MetricField& metric, const Point2& p) {
    const GridGeometry& g = U.geometry();
    const Point2 q = g.toGrid(p);
    const int c0 = std::clamp(int(std::floor(q.x())), 0, g.width - 2);
    const int r0 = std::clamp(int(std::floor(q.y())), 0, g.height - 2);
    const double fx = std::clamp(q.x() - c0, 0.0, 1.0), fy = std::clamp(q.y() - r0, 0.0, 1.0);
    const double u00 = U(r0, c0), u01 = U(r0, c0 + 1), u10 = U(r0 + 1, c0), u11 = U(r0 + 1, c0 + 1);
    if (std::isfinite(u00) && std::isfinite(u01) && std::isfinite(u10) && std::isfinite(u11))
        return (1 - fy) * ((1 - fx) * u00 + fx * u01) + fy * ((1 - fx) * u10 + fx * u11);
    double best = std::numeric_limits<double>::infinity();
    const Tensor2 m = metric.at(p);
    for (int dr = 0; dr < 2; ++dr)
        for (int dc = 0; dc < 2; ++dc) {
            const double u = U(r0 + dr, c0 + dc);
            if (std::isfinite(u)) best = std::min(best, u + m.norm(g.position(r0 + dr, c0 + dc) - p));
        }
    return best;
}

}  // namespace riemesh::refine
