#pragma once
/// \file square_mesh.hpp
/// Test helper: an n x n grid of squares on [0, 1]^2, each split into two ccw triangles along
/// its rising diagonal; interior vertices optionally jittered.

#include "riemesh/core/trimesh.hpp"

#include <random>

namespace riemesh::test {

/// Vertex (i, j) (row i, column j) is index i (n + 1) + j. Interior vertices move by up to
/// `jitter` / n per axis (uniform, from `seed`); jitter < 0.5 keeps every triangle ccw.
inline core::TriMesh squareMesh(int n, double jitter = 0, unsigned seed = 1) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-jitter, jitter);
    core::TriMesh m;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
            const bool inside = jitter > 0 && i > 0 && j > 0 && i < n && j < n;
            const double dx = inside ? u(rng) : 0, dy = inside ? u(rng) : 0;
            m.vertices.emplace_back((j + dx) / n, (i + dy) / n);
        }
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const int a = i * (n + 1) + j;
            m.triangles.push_back({a, a + 1, a + n + 2});
            m.triangles.push_back({a, a + n + 2, a + n + 1});
        }
    return m;
}

}  // namespace riemesh::test
