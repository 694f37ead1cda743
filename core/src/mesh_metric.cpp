#include "riemesh/core/mesh_metric.hpp"

#include "riemesh/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace riemesh::core {

namespace {

/// R diag(f(l1), f(l2)) R^T for the eigen-decomposition of t.
template <class F>
Tensor2 mapEigenvalues(const Tensor2& t, F f) {
    const TensorEigen e = t.eigen();
    return Tensor2::fromEigen(f(e.l1), f(e.l2), e.angleRad);
}

}  // namespace

Tensor2 tensorLog(const Tensor2& m) {
    if (!m.isSPD()) throw InputError("logarithm of a tensor that is not positive definite");
    return mapEigenvalues(m, [](double l) { return std::log(l); });
}

Tensor2 tensorExp(const Tensor2& m) {
    // exp(M) = e^a (cosh d I + sinh d / d (M - a I)) with a = trace / 2 and d = sqrt(((m11 - m22) / 2)^2 +
    // m12^2) (M - a I has eigenvalues +-d): e^(a+d) and e^(a-d) are exp(M)'s eigenvalues.
    const double a = 0.5 * (m.m11 + m.m22), b = 0.5 * (m.m11 - m.m22), d = std::hypot(b, m.m12);
    const double hi = std::exp(a + d), lo = std::exp(a - d), c = 0.5 * (hi + lo);
    const double s = d < 1e-3 ? std::exp(a) * (1 + d * d / 6) : 0.5 * (hi - lo) / d;
    return {c + s * b, s * m.m12, c - s * b};
}

MeshMetric::MeshMetric(TriMesh mesh, std::vector<Tensor2> tensors, const std::string& what)
    : mesh_(std::move(mesh)), tensors_(std::move(tensors)) {
    if (tensors_.size() != mesh_.vertices.size())
        throw InputError(what + ": " + std::to_string(tensors_.size()) + " tensors for " +
                         std::to_string(mesh_.vertices.size()) + " vertices");
    if (mesh_.vertices.empty()) throw InputError(what + ": the mesh has no vertices");
    logs_.reserve(tensors_.size());
    for (std::size_t v = 0; v < tensors_.size(); ++v) {
        const Tensor2& m = tensors_[v];
        if (!m.isSPD())
            throw InputError(what + ": the tensor (" + std::to_string(m.m11) + ", " + std::to_string(m.m12) + ", " +
                             std::to_string(m.m22) + ") at vertex " + std::to_string(v) + " is not positive definite");
        logs_.push_back(tensorLog(m));
    }
    buildLocator();
}

namespace {

/// Fills CSR buckets: start has nx*ny+1 entries, list the items of each cell in order.
template <class ForEachCell>
void fillBuckets(std::size_t items, int cells, std::vector<int>& start, std::vector<int>& list, ForEachCell cellsOf) {
    start.assign(std::size_t(cells) + 1, 0);
    for (std::size_t i = 0; i < items; ++i) cellsOf(i, [&](int c) { ++start[std::size_t(c) + 1]; });
    for (int c = 0; c < cells; ++c) start[std::size_t(c) + 1] += start[std::size_t(c)];
    list.resize(std::size_t(start.back()));
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < items; ++i)
        cellsOf(i, [&](int c) { list[std::size_t(fill[std::size_t(c)]++)] = int(i); });
}

}  // namespace

void MeshMetric::buildLocator() {
    Point2 lo = mesh_.vertices[0], hi = lo;
    for (const Point2& p : mesh_.vertices) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const Point2 ext = hi - lo;
    const double side = std::max({ext.x(), ext.y(), 1e-300});
    // About one triangle (or two vertices) per cell.
    const double items = double(std::max(mesh_.triangles.size(), mesh_.vertices.size() / 2 + 1));
    const double area = std::max(ext.x() * ext.y(), side * side * 1e-6);
    cell_ = std::max(std::sqrt(area / items), side / 4096);
    lo_ = lo;
    nx_ = std::max(1, int(std::ceil(ext.x() / cell_)) + 1);
    ny_ = std::max(1, int(std::ceil(ext.y() / cell_)) + 1);
    const auto cellX = [&](double x) { return std::clamp(int((x - lo_.x()) / cell_), 0, nx_ - 1); };
    const auto cellY = [&](double y) { return std::clamp(int((y - lo_.y()) / cell_), 0, ny_ - 1); };
    const int n = int(mesh_.vertices.size());
    fillBuckets(mesh_.triangles.size(), nx_ * ny_, triStart_, triList_, [&](std::size_t t, auto add) {
        const auto& tri = mesh_.triangles[t];
        if (std::any_of(tri.begin(), tri.end(), [n](int v) { return v < 0 || v >= n; })) return;
        Point2 a = mesh_.vertices[std::size_t(tri[0])], b = a;
        for (int k = 1; k < 3; ++k) {
            a = a.cwiseMin(mesh_.vertices[std::size_t(tri[k])]);
            b = b.cwiseMax(mesh_.vertices[std::size_t(tri[k])]);
        }
        for (int y = cellY(a.y()); y <= cellY(b.y()); ++y)
            for (int x = cellX(a.x()); x <= cellX(b.x()); ++x) add(y * nx_ + x);
    });
    fillBuckets(mesh_.vertices.size(), nx_ * ny_, vertStart_, vertList_, [&](std::size_t v, auto add) {
        add(cellY(mesh_.vertices[v].y()) * nx_ + cellX(mesh_.vertices[v].x()));
    });
}

MeshLocation MeshMetric::locate(const Point2& p) const {
    MeshLocation loc;
    const int cx = int(std::floor((p.x() - lo_.x()) / cell_)), cy = int(std::floor((p.y() - lo_.y()) / cell_));
    if (cx < 0 || cy < 0 || cx >= nx_ || cy >= ny_) return loc;
    const std::size_t c = std::size_t(cy * nx_ + cx);
    double bestMin = -std::numeric_limits<double>::infinity();
    for (int i = triStart_[c]; i < triStart_[c + 1]; ++i) {
        const auto& tri = mesh_.triangles[std::size_t(triList_[std::size_t(i)])];
        const Point2& a = mesh_.vertices[std::size_t(tri[0])];
        const Point2& b = mesh_.vertices[std::size_t(tri[1])];
        const Point2& d = mesh_.vertices[std::size_t(tri[2])];
        const double area = orient2d(a, b, d);
        if (!(area > 0)) continue;
        const std::array<double, 3> w{orient2d(p, b, d) / area, orient2d(a, p, d) / area, orient2d(a, b, p) / area};
        const double m = std::min({w[0], w[1], w[2]});
        // The triangle where p is "most inside"; a small negative weight (rounding on an edge) is accepted.
        if (m > bestMin) {
            bestMin = m;
            loc.triangle = triList_[std::size_t(i)];
            loc.barycentric = w;
        }
    }
    if (bestMin < -1e-10) loc.triangle = -1;
    return loc;
}

int MeshMetric::nearestVertex(const Point2& p) const {
    const int cx = std::clamp(int(std::floor((p.x() - lo_.x()) / cell_)), 0, nx_ - 1);
    const int cy = std::clamp(int(std::floor((p.y() - lo_.y()) / cell_)), 0, ny_ - 1);
    int best = -1;
    double bestD2 = std::numeric_limits<double>::infinity();
    for (int ring = 0; ring <= std::max(nx_, ny_); ++ring) {
        // Cells of ring r (and beyond) are at least (r - 1) cells away from p.
        const double reach = (ring - 1) * cell_;
        if (best >= 0 && reach > 0 && reach * reach > bestD2) break;
        for (int y = cy - ring; y <= cy + ring; ++y)
            for (int x = cx - ring; x <= cx + ring; ++x) {
                if (std::max(std::abs(x - cx), std::abs(y - cy)) != ring || x < 0 || y < 0 || x >= nx_ || y >= ny_)
                    continue;
                const std::size_t c = std::size_t(y * nx_ + x);
                for (int i = vertStart_[c]; i < vertStart_[c + 1]; ++i) {
                    const int v = vertList_[std::size_t(i)];
                    const double d2 = (mesh_.vertices[std::size_t(v)] - p).squaredNorm();
                    if (d2 < bestD2) {
                        bestD2 = d2;
                        best = v;
                    }
                }
            }
    }
    return best;
}

Tensor2 MeshMetric::at(const Point2& p) const {
    const MeshLocation loc = locate(p);
    if (loc.triangle < 0) return tensors_[std::size_t(nearestVertex(p))];
    const auto& tri = mesh_.triangles[std::size_t(loc.triangle)];
    Tensor2 l(0, 0, 0);
    for (int k = 0; k < 3; ++k) l = l + loc.barycentric[std::size_t(k)] * logs_[std::size_t(tri[std::size_t(k)])];
    return tensorExp(l);
}

MetricField MeshMetric::toGrid(const GridGeometry& canvas) const {
    canvas.validate("mesh metric canvas");
    Grid2<Tensor2> t(canvas);
    // Triangle by triangle over the nodes of its bounding box (no point location per node); a
    // node on an edge takes the first triangle's value (the interpolant is continuous there).
    std::vector<char> done(t.size(), 0);
    const double h = canvas.spacing;
    const int n = int(mesh_.vertices.size());
    for (const auto& tri : mesh_.triangles) {
        if (std::any_of(tri.begin(), tri.end(), [n](int v) { return v < 0 || v >= n; })) continue;
        const Point2 &a = mesh_.vertices[std::size_t(tri[0])], &b = mesh_.vertices[std::size_t(tri[1])],
                     &c = mesh_.vertices[std::size_t(tri[2])];
        const double area = orient2d(a, b, c);
        if (!(area > 0)) continue;
        const Point2 lo = a.cwiseMin(b).cwiseMin(c) - canvas.origin, hi = a.cwiseMax(b).cwiseMax(c) - canvas.origin;
        const int x0 = std::max(0, int(std::ceil(lo.x() / h - 1e-9))),
                  x1 = std::min(canvas.width - 1, int(hi.x() / h + 1e-9));
        const int y0 = std::max(0, int(std::ceil(lo.y() / h - 1e-9))),
                  y1 = std::min(canvas.height - 1, int(hi.y() / h + 1e-9));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const std::size_t i = std::size_t(y) * std::size_t(canvas.width) + std::size_t(x);
                if (done[i]) continue;
                const Point2 p = canvas.position(i);
                const double w0 = orient2d(p, b, c) / area, w1 = orient2d(a, p, c) / area,
                             w2 = orient2d(a, b, p) / area;
                if (std::min({w0, w1, w2}) < -1e-10) continue;
                t[i] = tensorExp(w0 * logs_[std::size_t(tri[0])] + w1 * logs_[std::size_t(tri[1])] +
                                 w2 * logs_[std::size_t(tri[2])]);
                done[i] = 1;
            }
    }
    for (std::size_t i = 0; i < t.size(); ++i)
        if (!done[i]) t[i] = at(canvas.position(i));  // outside the mesh: the nearest vertex's tensor
    return MetricField(std::move(t));
}

GridGeometry MeshMetric::canvasFor(double spacing) const {
    Point2 lo = mesh_.vertices[0], hi = lo;
    for (const Point2& p : mesh_.vertices) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const double side = std::max(hi.x() - lo.x(), hi.y() - lo.y());
    if (!(side > 0)) throw InputError("mesh metric: the mesh's vertices span no area");
    if (!(spacing > 0)) {
        double finest = std::numeric_limits<double>::infinity();
        for (const Tensor2& m : tensors_) finest = std::min(finest, 1.0 / std::sqrt(m.eigen().l2));
        spacing = std::clamp(0.5 * finest, side / 2048, side / 256);
    }
    GridGeometry g;
    g.origin = lo;
    g.spacing = spacing;
    g.width = int(std::ceil((hi.x() - lo.x()) / spacing - 1e-9)) + 1;
    g.height = int(std::ceil((hi.y() - lo.y()) / spacing - 1e-9)) + 1;
    g.width = std::max(g.width, 2);
    g.height = std::max(g.height, 2);
    return g;
}

}  // namespace riemesh::core
