#include "riemesh/imaging/planar_delaunay.hpp"

#include "riemesh/core/internal/hilbert.hpp"
#include "rmz_delaunay.hpp"

#include "riemesh/core/error.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>

namespace riemesh::imaging {

namespace {

/// The exact Delaunay triangulation of `m.vertices` when they are all pixel-lattice points and
/// hold the rectangle's four corners (the image pipeline's samples are), with LatticeDelaunay:
/// integer predicates and a fixed rule for co-circular points, so the triangles do not depend on
/// the insertion order, which follows a Hilbert curve (short location walks, and each point
/// lands among points near it, so that few edges flip). Returns
/// false, with m.triangles untouched, when the points do not qualify.
bool latticeTriangulation(core::TriMesh& m, int width, int height) {
    if (width > 32768 || height > 32768) return false;
    const double w = width - 1, h = height - 1;
    std::array<int, 4> corner{-1, -1, -1, -1};  // LatticeDelaunay's vertices 0..3
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
        const core::Point2& p = m.vertices[i];
        if (p.x() != std::round(p.x()) || p.y() != std::round(p.y())) return false;
        const int c = p.y() == 0   ? (p.x() == 0   ? 0
                                      : p.x() == w ? 1
                                                   : -1)
                      : p.y() == h ? (p.x() == w   ? 2
                                      : p.x() == 0 ? 3
                                                   : -1)
                                   : -1;
        if (c >= 0) corner[std::size_t(c)] = int(i);
    }
    if (*std::min_element(corner.begin(), corner.end()) < 0) return false;
    const std::size_t n = m.vertices.size();
    auto key = [&](std::size_t i) {
        return core::internal::hilbertIndex(std::uint32_t(std::lround(m.vertices[i].x())),
                                            std::uint32_t(std::lround(m.vertices[i].y())));
    };
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    detail::LatticeDelaunay dt(width, height);
    std::vector<int> meshVertex(n + 4, -1);
    for (int c = 0; c < 4; ++c) meshVertex[std::size_t(c)] = corner[std::size_t(c)];
    for (std::size_t i : order)
        if (std::find(corner.begin(), corner.end(), int(i)) == corner.end())
            meshVertex[std::size_t(
                dt.insert(int(std::lround(m.vertices[i].x())), int(std::lround(m.vertices[i].y()))))] = int(i);
    m.triangles.reserve(dt.triangles().size());
    for (const auto& tr : dt.triangles()) {
        std::array<int, 3> t{meshVertex[std::size_t(tr[0])], meshVertex[std::size_t(tr[1])],
                             meshVertex[std::size_t(tr[2])]};
        if (core::orient2d(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]) < 0) std::swap(t[1], t[2]);
        m.triangles.push_back(t);
    }
    return true;
}

}  // namespace

std::vector<core::Point2> rectangleBoundaryPoints(int width, int height, double spacingPx) {
    if (width < 2 || height < 2) throw core::InputError("boundary points: the image must be at least 2 x 2 pixels");
    if (!(spacingPx > 0)) throw core::InputError("boundary points: spacing must be positive");
    std::vector<core::Point2> out;
    const double w = width - 1, h = height - 1;
    const int nx = std::max(1, int(std::lround(w / spacingPx))), ny = std::max(1, int(std::lround(h / spacingPx)));
    for (int i = 0; i <= nx; ++i) {
        const double x = std::round(w * i / nx);
        out.emplace_back(x, 0.0);
        out.emplace_back(x, h);
    }
    for (int j = 1; j < ny; ++j) {
        const double y = std::round(h * j / ny);
        out.emplace_back(0.0, y);
        out.emplace_back(w, y);
    }
    return out;
}

core::TriMesh delaunayTriangulation(const std::vector<core::Point2>& points, int width, int height) {
    core::TriMesh m;
    std::map<std::pair<long long, long long>, int> id;  // positions rounded to 1e-6 px
    for (std::size_t i = 0; i < points.size(); ++i) {
        const core::Point2& p = points[i];
        if (!(p.x() >= -1e-9 && p.y() >= -1e-9 && p.x() <= width - 1 + 1e-9 && p.y() <= height - 1 + 1e-9))
            throw core::InputError("delaunayTriangulation: point " + std::to_string(i) + " lies outside the image");
        const auto key = std::make_pair(std::llround(p.x() * 1e6), std::llround(p.y() * 1e6));
        const bool fresh = id.emplace(key, int(m.vertices.size())).second;
        if (fresh) m.vertices.push_back(p);
    }
    if (m.vertices.size() < 3) throw core::InputError("delaunayTriangulation: fewer than 3 distinct points");
    if (latticeTriangulation(m, width, height)) {
        core::validateMesh(m, "Delaunay triangulation of " + std::to_string(m.vertices.size()) + " points");
        return m;
    }
    cv::Subdiv2D sd(cv::Rect(-2, -2, width + 4, height + 4));
    std::map<std::pair<float, float>, int> byPosition;  // Subdiv2D reports float positions
    for (std::size_t v = 0; v < m.vertices.size(); ++v) {
        const cv::Point2f q(float(m.vertices[v].x()), float(m.vertices[v].y()));
        if (!byPosition.emplace(std::make_pair(q.x, q.y), int(v)).second)
            throw core::InputError("delaunayTriangulation: points closer than float precision");
        sd.insert(q);
    }
    std::vector<cv::Vec6f> list;
    sd.getTriangleList(list);  // triangles with a virtual outer vertex are left out by OpenCV
    for (const cv::Vec6f& f : list) {
        std::array<int, 3> t{};
        bool ok = true;
        for (int k = 0; k < 3 && ok; ++k) {
            const auto it = byPosition.find({f[2 * k], f[2 * k + 1]});
            ok = it != byPosition.end();
            if (ok) t[std::size_t(k)] = it->second;
        }
        if (!ok) continue;
        const double o = core::orient2d(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
        if (std::abs(o) < 1e-12) continue;
        if (o < 0) std::swap(t[1], t[2]);
        m.triangles.push_back(t);
    }
    // Subdiv2D uses floating-point predicates: check that the triangles tile the convex hull
    // (the rectangle when its corners are among the points) instead of trusting it.
    double area = 0;
    for (std::size_t t = 0; t < m.triangles.size(); ++t) area += 0.5 * m.doubleArea(t);
    std::vector<cv::Point2f> pts, hull;
    for (const core::Point2& p : m.vertices) pts.emplace_back(float(p.x()), float(p.y()));
    cv::convexHull(pts, hull);
    const double hullArea = cv::contourArea(hull);
    if (std::abs(area - hullArea) > 1e-6 * std::max(1.0, hullArea))
        throw core::InputError("delaunayTriangulation: triangles cover " + std::to_string(area) + " px^2 of a " +
                               std::to_string(hullArea) + " px^2 hull (degenerate point configuration)");
    core::validateMesh(m, "Delaunay triangulation of " + std::to_string(m.vertices.size()) + " points");
    return m;
}

}  // namespace riemesh::imaging
