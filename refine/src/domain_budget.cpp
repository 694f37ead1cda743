#include "riemesh/core/error.hpp"
#include "riemesh/refine/domain_mesher.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace riemesh::refine {

namespace {

/// Mean of sqrt(det M) over the domain, sampled on a grid of at most about 256 x 256 nodes over
/// its bounding box (the nodes inside it; the whole box when none is: a domain thinner than a node).
double meanDensity(const core::Domain& domain, const core::MetricField& metric) {
    const core::Box2 box = domain.bounds();
    const double w = box.max.x() - box.min.x(), h = box.max.y() - box.min.y();
    core::GridGeometry g;
    g.spacing = std::max(std::max(w, h) / 255, 1e-300);
    g.origin = box.min;
    g.width = int(std::ceil(w / g.spacing)) + 1;
    g.height = int(std::ceil(h / g.spacing)) + 1;
    const core::Grid2<std::uint8_t> inside = domain.rasterize(g);
    double in = 0, inCount = 0, all = 0;
    for (std::size_t k = 0; k < g.size(); ++k) {
        const double d = std::sqrt(std::max(metric.at(g.position(k)).det(), 0.0));
        all += d;
        if (inside[k]) in += d, inCount += 1;
    }
    return inCount > 0 ? in / inCount : all / double(g.size());
}

std::string number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", x);
    return buf;
}

}  // namespace

MeshSizeEstimate estimateMeshSize(const core::Domain& domain, const core::MetricField* metric,
                                  const DomainMeshOptions& options) {
    MeshSizeEstimate e;
    const double density = metric ? meanDensity(domain, *metric) : 1.0;
    e.metricArea = domain.area() * density;
    const double unitTriangle = std::sqrt(3.0) / 4;  // area of the equilateral triangle of side 1
    const auto& faces = domain.faces();
    for (std::size_t f = 0; f < faces.size(); ++f) {
        double size = options.targetEdge;
        for (const auto& [attribute, regionSize] : options.regionSizes)
            if (faces[f].region >= 0 && domain.faceAttribute(int(f)) == attribute && regionSize > 0)
                size = size > 0 ? std::min(size, regionSize) : regionSize;
        double t = 0;
        if (size > 0) t = faces[f].area * density / (unitTriangle * size * size);
        const double maxArea = domain.faceMaxArea(int(f));
        if (maxArea > 0) t = std::max(t, faces[f].area / maxArea);
        e.triangles += t;
    }
    e.points = e.triangles / 2;  // Euler: a large planar triangulation has about half as many vertices
    return e;
}

void requireWithinBudget(const MeshSizeEstimate& e, const DomainMeshOptions& options) {
    if (!(e.points > double(options.maxPoints))) return;
    const std::string why = options.targetEdge > 0 ? "the domain's area in the metric, " + number(e.metricArea) +
                                                         ", over sqrt(3)/4 L^2 with L = " + number(options.targetEdge)
                                                   : std::string("the regions' sizes and max areas");
    throw core::InputError("the size asks for about " + number(e.triangles) + " triangles and " + number(e.points) +
                           " points (" + why + "), above the point budget of " + std::to_string(options.maxPoints) +
                           " points; use a larger size or raise the budget (--max-points)");
}

}  // namespace riemesh::refine
