#include "riemesh/fastmarch/geodesic_path.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/fastmarch/hopf_lax.hpp"
#include "riemesh/fastmarch/stencil.hpp"

#include "grid_cells.hpp"
#include "path_relax.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

namespace riemesh::fastmarch {

using core::GridGeometry;
using core::InputError;
using core::Point2;

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Stencil offsets (grid steps) of node x, as the fast marcher built them.
int stencilOffsets(const core::Tensor2& m, StencilKind kind, Eigen::Vector2i* out) {
    if (kind == StencilKind::EightNeighbour) {
        const Eigen::Vector2i o[8] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
        std::copy(o, o + 8, out);
        return 8;
    }
    const auto hex = hexagon(sellingSuperbase(m));
    std::copy(hex.begin(), hex.end(), out);
    return 6;
}

// Upwind (characteristic) direction at node x, pointing back toward the source: the direction
// to the optimal point of the smallest local update of x from its current neighbours (stencil
// triangles, one-sided updates from stencil vertices and from the 8 grid neighbours). This is
// -M^{-1} grad U with the upwind gradient of the scheme. Unit Euclidean length; nullopt when
// no neighbour holds a finite value.
std::optional<Point2> nodeDirection(const core::MetricField& metric, const core::Grid2<double>& u, std::size_t x,
                                    StencilKind kind) {
    const GridGeometry& g = u.geometry();
    const core::Tensor2& m = metric.node(x);
    const int row = g.rowOf(x), col = g.colOf(x);
    const double h = g.spacing;
    auto valueAt = [&](const Eigen::Vector2i& o) {
        return g.inBounds(row + o.y(), col + o.x()) ? u(row + o.y(), col + o.x()) : kInfinity;
    };
    Eigen::Vector2i off[16];
    const int n = stencilOffsets(m, kind, off);
    double best = kInfinity;
    Point2 dir(0, 0);
    auto consider = [&](double value, const Point2& d) {
        if (value < best) {
            best = value;
            dir = d;
        }
    };
    for (int k = 0; k < n; ++k) {
        const Point2 a = h * off[k].cast<double>(), b = h * off[(k + 1) % n].cast<double>();
        const double ua = valueAt(off[k]), ub = valueAt(off[(k + 1) % n]);
        if (std::isfinite(ua)) consider(ua + m.norm(a), a);
        if (!std::isfinite(ua) || !std::isfinite(ub)) continue;
        const TriangleUpdate t = solveTriangle(m.quad(a), m.dot(a, b), m.quad(b), ua, ub);
        if (t.valid) consider(t.value, t.weightU * a + t.weightV * b);
    }
    for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
            const Eigen::Vector2i o(dc, dr);
            const double v = (dr || dc) ? valueAt(o) : kInfinity;
            if (std::isfinite(v)) consider(v + m.norm(h * o.cast<double>()), h * o.cast<double>());
        }
    if (!std::isfinite(best) || !(dir.norm() > 0)) return std::nullopt;
    return Point2(dir.normalized());
}

// Bilinear blend of the corner directions of the cell holding p (corners without one skipped).
std::optional<Point2> descent(const core::MetricField& metric, const core::Grid2<double>& u, const Point2& p,
                              StencilKind kind) {
    const CellCorners c = cellCorners(u.geometry(), p);
    const double w[4] = {(1 - c.fx) * (1 - c.fy), c.fx * (1 - c.fy), (1 - c.fx) * c.fy, c.fx * c.fy};
    Point2 d(0, 0);
    double weight = 0;
    for (int i = 0; i < c.count; ++i) {
        if (!std::isfinite(u[c.node[i]])) continue;
        const std::optional<Point2> di = nodeDirection(metric, u, c.node[i], kind);
        if (!di) continue;
        d += w[i] * *di;
        weight += w[i];
    }
    if (!(weight > 0)) return std::nullopt;
    const double n = d.norm();
    if (!(n > 0)) return Point2(0, 0);
    return Point2(d / n);
}

// The source the path from p goes to: label of p's nearest node, nearest source with it.
int pickSource(const core::Grid2<std::int32_t>& labels, const std::vector<Source>& sources, const Point2& p) {
    const std::int32_t label = labels[nearestNode(labels.geometry(), p)];
    int best = -1;
    double bestD = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < sources.size(); ++i) {
        const double d = (sources[i].position - p).norm();
        if (sources[i].label == label && d < bestD) {
            bestD = d;
            best = int(i);
        }
    }
    return best;
}

// Replaces the backtracked polyline by its length-minimising relaxation when that is shorter
// and stays where the distance map is finite (so it cannot cut through walls or unreached parts).
void keepRelaxedIfBetter(const core::MetricField& metric, const core::Grid2<double>& u, int iterations,
                         GeodesicPathResult& r) {
    std::vector<Point2> relaxed = relaxPath(metric, r.points, iterations);
    for (const Point2& q : relaxed) {
        if (!u.geometry().contains(q)) return;
        const CellCorners c = cellCorners(u.geometry(), q);
        for (int i = 0; i < c.count; ++i)
            if (!std::isfinite(u[c.node[i]])) return;
    }
    const double len = polylineLength(metric, relaxed);
    if (!(len < r.length)) return;
    r.points = std::move(relaxed);
    r.length = len;
    r.relaxed = true;
}

}  // namespace

GeodesicPathResult geodesicPath(const core::MetricField& metric, const core::Grid2<double>& distance,
                                const core::Grid2<std::int32_t>& labels, const std::vector<Source>& sources,
                                const Point2& from, const GeodesicPathOptions& options) {
    const GridGeometry& g = distance.geometry();
    if (metric.geometry().size() != g.size() || labels.size() != g.size())
        throw InputError("geodesicPath: metric, distance and label grids differ in size");
    if (!from.allFinite() || !g.contains(from)) {
        std::ostringstream os;
        os << "geodesic path start (" << from.x() << ", " << from.y() << ") is outside the grid";
        throw InputError(os.str());
    }
    GeodesicPathResult r;
    r.points.push_back(from);
    r.sourceIndex = pickSource(labels, sources, from);
    if (r.sourceIndex < 0) return r;  // Unreachable: no labelled source there
    const Point2 target = sources[std::size_t(r.sourceIndex)].position;
    r.label = sources[std::size_t(r.sourceIndex)].label;
    const double h = options.stepGridSteps * g.spacing;
    const double snap = options.snapRadiusSteps * g.spacing;
    const std::size_t maxSteps =
        options.maxSteps ? options.maxSteps : std::size_t(16.0 * (g.width + g.height) / options.stepGridSteps);
    auto addSegment = [&](const Point2& a, const Point2& b) {
        r.length += metric.at(0.5 * (a + b)).norm(b - a);
        r.points.push_back(b);
    };
    Point2 x = from;
    for (std::size_t n = 0;; ++n) {
        if ((x - target).lpNorm<Eigen::Infinity>() <= snap) {
            addSegment(x, target);
            r.stop = PathStop::ReachedSource;
            r.backtrackedLength = r.length;
            if (options.relaxIterations > 0) keepRelaxedIfBetter(metric, distance, options.relaxIterations, r);
            return r;
        }
        if (n == maxSteps) {
            r.stop = PathStop::MaxSteps;
            return r;
        }
        const std::optional<Point2> d1 = descent(metric, distance, x, options.stencil);
        if (!d1) return r;  // Unreachable
        if (d1->isZero()) {
            r.stop = PathStop::Stalled;
            return r;
        }
        const std::optional<Point2> d2 = descent(metric, distance, x + 0.5 * h * *d1, options.stencil);
        const Point2 d = (d2 && !d2->isZero()) ? *d2 : *d1;
        addSegment(x, x + h * d);
        x = r.points.back();
    }
}

GeodesicPathResult geodesicPath(const core::MetricField& metric, const FastMarchResult& result, const Point2& from,
                                const GeodesicPathOptions& options) {
    GeodesicPathOptions opt = options;
    opt.stencil = result.stencil;
    return geodesicPath(metric, result.distance, result.labels, result.sources, from, opt);
}

}  // namespace riemesh::fastmarch
