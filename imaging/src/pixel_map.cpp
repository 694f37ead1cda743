#include "riemesh/imaging/pixel_map.hpp"

#include "riemesh/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace riemesh::imaging {

std::array<double, 3> barycentric(const core::Point2& a, const core::Point2& b, const core::Point2& c,
                                  const core::Point2& p) {
    const double d = core::orient2d(a, b, c);
    const double w1 = core::orient2d(a, p, c) / d;
    const double w2 = core::orient2d(a, b, p) / d;
    return {1.0 - w1 - w2, w1, w2};
}

void rebuildTrianglePixelLists(PixelMap& map, std::size_t triangleCount) {
    map.start.assign(triangleCount + 1, 0);
    for (std::int32_t t : map.triangle)
        if (t >= 0) ++map.start[std::size_t(t) + 1];
    for (std::size_t t = 0; t < triangleCount; ++t) map.start[t + 1] += map.start[t];
    map.pixels.assign(map.start.back(), 0);
    std::vector<std::uint32_t> fill(map.start.begin(), map.start.end() - 1);
    for (std::size_t p = 0; p < map.triangle.size(); ++p)
        if (map.triangle[p] >= 0) map.pixels[fill[std::size_t(map.triangle[p])]++] = std::uint32_t(p);
    map.uncovered = map.triangle.size() - map.pixels.size();
}

namespace {

/// The x range [lo, hi] where the horizontal line at height y meets triangle abc (lo > hi when
/// it misses it).
void rowSpan(const core::Point2& a, const core::Point2& b, const core::Point2& c, double y, double& lo, double& hi) {
    lo = 1e300, hi = -1e300;
    const core::Point2* e[3][2] = {{&a, &b}, {&b, &c}, {&c, &a}};
    for (const auto& pq : e) {
        const core::Point2 &p = *pq[0], &q = *pq[1];
        if (y < std::min(p.y(), q.y()) || y > std::max(p.y(), q.y())) continue;
        if (p.y() == q.y()) {
            lo = std::min({lo, p.x(), q.x()}), hi = std::max({hi, p.x(), q.x()});
            continue;
        }
        const double x = p.x() + (y - p.y()) * (q.x() - p.x()) / (q.y() - p.y());
        lo = std::min(lo, x), hi = std::max(hi, x);
    }
}

}  // namespace

PixelMap rasterizeMesh(const core::TriMesh& mesh, int width, int height) {
    if (width < 1 || height < 1)
        throw core::InputError("rasterizeMesh: image size must be positive, got " + std::to_string(width) + " x " +
                               std::to_string(height));
    PixelMap map;
    map.width = width;
    map.height = height;
    map.triangle.assign(std::size_t(width) * std::size_t(height), -1);
    map.weights.assign(map.triangle.size(), {0.f, 0.f, 0.f});
    const int n = int(mesh.vertices.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        for (int v : tri)
            if (v < 0 || v >= n)
                throw core::InputError("rasterizeMesh: triangle " + std::to_string(t) + " uses vertex " +
                                       std::to_string(v) + "; the mesh has " + std::to_string(n));
        const core::Point2& a = mesh.vertices[std::size_t(tri[0])];
        const core::Point2& b = mesh.vertices[std::size_t(tri[1])];
        const core::Point2& c = mesh.vertices[std::size_t(tri[2])];
        if (!(std::abs(core::orient2d(a, b, c)) > 0)) continue;  // degenerate: holds no pixel
        const int x0 = std::max(0, int(std::ceil(std::min({a.x(), b.x(), c.x()}) - 1e-9)));
        const int x1 = std::min(width - 1, int(std::floor(std::max({a.x(), b.x(), c.x()}) + 1e-9)));
        const int y0 = std::max(0, int(std::ceil(std::min({a.y(), b.y(), c.y()}) - 1e-9)));
        const int y1 = std::min(height - 1, int(std::floor(std::max({a.y(), b.y(), c.y()}) + 1e-9)));
        for (int y = y0; y <= y1; ++y) {
            // scanline: only the pixels near the row's span get the exact inside test
            double lo, hi;
            rowSpan(a, b, c, std::clamp(double(y), std::min({a.y(), b.y(), c.y()}), std::max({a.y(), b.y(), c.y()})),
                    lo, hi);
            const int xs = std::max(x0, int(std::floor(lo)) - 1), xe = std::min(x1, int(std::ceil(hi)) + 1);
            for (int x = xs; x <= xe; ++x) {
                const std::size_t p = std::size_t(y) * std::size_t(width) + std::size_t(x);
                if (map.triangle[p] >= 0) continue;
                const auto w = barycentric(a, b, c, core::Point2(x, y));
                if (w[0] < -kInsideTolerance || w[1] < -kInsideTolerance || w[2] < -kInsideTolerance) continue;
                map.triangle[p] = std::int32_t(t);
                map.weights[p] = {float(w[0]), float(w[1]), float(w[2])};
            }
        }
    }
    rebuildTrianglePixelLists(map, mesh.triangles.size());
    return map;
}

}  // namespace riemesh::imaging
