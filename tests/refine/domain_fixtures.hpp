#pragma once
// Shared fixtures of the domain-meshing tests: sample domains, metrics, mesh invariants.

#include "riemesh/core/domain.hpp"
#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/tensor.hpp"
#include "riemesh/core/trimesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <utility>

namespace dtest {

using riemesh::core::Domain;
using riemesh::core::GridGeometry;
using riemesh::core::MetricField;
using riemesh::core::Point2;
using riemesh::core::Tensor2;
using riemesh::core::TriMesh;

inline std::string sample(const std::string& name) { return std::string(RIEMESH_SOURCE_DIR) + "/samples/" + name; }
inline Domain load(const std::string& name) { return riemesh::core::readPoly(sample(name)); }

/// A grid covering [lo, hi]^2 with n x n nodes.
inline GridGeometry square(double lo, double hi, int n) {
    GridGeometry g;
    g.width = g.height = n;
    g.origin = Point2(lo, lo);
    g.spacing = (hi - lo) / (n - 1);
    return g;
}

/// Metric whose cheap direction turns with x + y: R(t) diag(1/s1^2, 1/s2^2) R(t)^T, t = pi (x + y) / L.
inline MetricField rotatingMetric(const GridGeometry& g, double s1, double s2, double period) {
    riemesh::core::Grid2<Tensor2> t(g);
    for (int r = 0; r < g.height; ++r)
        for (int c = 0; c < g.width; ++c) {
            const Point2 p = g.position(r, c);
            t(r, c) = Tensor2::fromSizes(s1, s2, std::numbers::pi * (p.x() + p.y()) / period);
        }
    return MetricField(std::move(t));
}

/// Distance from p to segment ab.
inline double segDist(const Point2& p, const Point2& a, const Point2& b) {
    const Point2 d = b - a;
    const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (a + t * d - p).norm();
}

/// Checks the invariants of a domain mesh: valid, CCW, inside, area, boundary conformity.
inline void expectConforming(const Domain& dom, const TriMesh& mesh) {
    const auto check = riemesh::core::checkMesh(mesh);
    ASSERT_TRUE(check.ok()) << check.summary();
    double area = 0;
    std::map<std::pair<int, int>, int> edgeUse;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& T = mesh.triangles[t];
        ASSERT_GT(mesh.doubleArea(t), 0) << "triangle " << t << " not counter-clockwise";
        area += 0.5 * mesh.doubleArea(t);
        const Point2 g = (mesh.vertices[T[0]] + mesh.vertices[T[1]] + mesh.vertices[T[2]]) / 3.0;
        ASSERT_TRUE(dom.contains(g)) << "triangle " << t << " outside the domain";
        for (int k = 0; k < 3; ++k) {
            int a = T[k], b = T[(k + 1) % 3];
            edgeUse[{std::min(a, b), std::max(a, b)}]++;
        }
    }
    EXPECT_NEAR(area, dom.area(), 1e-9 * dom.area());
    // Boundary edges lie on input segments, and every input segment is covered by them.
    const double scale = std::max(dom.bounds().max.x() - dom.bounds().min.x(), dom.bounds().max.y() - dom.bounds().min.y());
    std::vector<double> covered(dom.segments().size(), 0);
    for (const auto& [e, n] : edgeUse) {
        if (n != 1) continue;
        const Point2& p = mesh.vertices[e.first];
        const Point2& q = mesh.vertices[e.second];
        int found = -1;
        for (std::size_t s = 0; s < dom.segments().size() && found < 0; ++s) {
            const Point2& a = dom.vertices()[dom.segments()[s].a];
            const Point2& b = dom.vertices()[dom.segments()[s].b];
            if (segDist(p, a, b) < 1e-9 * scale && segDist(q, a, b) < 1e-9 * scale) found = int(s);
        }
        ASSERT_GE(found, 0) << "boundary edge (" << e.first << ", " << e.second << ") on no input segment";
        covered[std::size_t(found)] += (p - q).norm();
    }
    for (std::size_t s = 0; s < dom.segments().size(); ++s) {
        const double len = (dom.vertices()[dom.segments()[s].a] - dom.vertices()[dom.segments()[s].b]).norm();
        EXPECT_NEAR(covered[s], len, 1e-9 * scale) << "segment " << s << " not covered by mesh edges";
    }
}

/// Smallest Euclidean angle of triangle t, degrees.
inline double minAngleDeg(const TriMesh& m, std::size_t t) {
    const auto& T = m.triangles[t];
    double best = 180;
    for (int k = 0; k < 3; ++k) {
        const Point2 u = m.vertices[T[(k + 1) % 3]] - m.vertices[T[k]];
        const Point2 v = m.vertices[T[(k + 2) % 3]] - m.vertices[T[k]];
        best = std::min(best, std::acos(std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0)) * 180 / std::numbers::pi);
    }
    return best;
}

}  // namespace dtest
