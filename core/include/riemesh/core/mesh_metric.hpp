#pragma once
/// \file mesh_metric.hpp
/// A Riemannian metric given at the vertices of a triangle mesh (the form solvers and
/// BAMG / MMG use), with point location and interpolation.
///
/// Inside a triangle the metric is interpolated linearly in the log-Euclidean sense:
/// M(p) = exp(sum_i b_i log M_i) with b the barycentric coordinates of p. This is SPD for any
/// weights, keeps the determinant's geometric mean (sizes interpolate geometrically, not
/// harmonically as the entry-wise mean does), and is exact at the vertices. Outside the mesh a
/// point takes the tensor of the nearest vertex.
///
/// riemesh's algorithms work on a grid MetricField (fast marching needs node tensors, the
/// mesher and the optimiser bilinear look-ups); a mesh metric enters them through toGrid(),
/// which samples this interpolant at the nodes of a canvas (see canvasFor()).

#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/trimesh.hpp"

#include <array>
#include <string>
#include <vector>

namespace riemesh::core {

/// The matrix logarithm of an SPD tensor (log of the eigenvalues, same eigenvectors); throws
/// InputError unless SPD. With tensorExp it gives log-Euclidean means exp(sum w_i log M_i).
Tensor2 tensorLog(const Tensor2& m);
/// The matrix exponential of a symmetric tensor (always SPD).
Tensor2 tensorExp(const Tensor2& m);

/// Where a point lies in a mesh.
struct MeshLocation {
    int triangle = -1;                    ///< containing triangle, -1 outside the mesh
    std::array<double, 3> barycentric{};  ///< weights of the triangle's corners (sum 1)
};

class MeshMetric {
public:
    MeshMetric() = default;
    /// One tensor per vertex of `mesh`; throws InputError when the counts differ or (naming
    /// `what` and the vertex) a tensor is not SPD.
    MeshMetric(TriMesh mesh, std::vector<Tensor2> tensors, const std::string& what = "mesh metric");

    const TriMesh& mesh() const { return mesh_; }
    const std::vector<Tensor2>& tensors() const { return tensors_; }
    const Tensor2& vertex(std::size_t v) const { return tensors_[v]; }

    /// The triangle containing p (on an edge: either neighbour) and its barycentric weights.
    MeshLocation locate(const Point2& p) const;
    /// Nearest vertex to p (Euclidean).
    int nearestVertex(const Point2& p) const;
    /// Log-Euclidean interpolation inside the mesh, the nearest vertex's tensor outside.
    Tensor2 at(const Point2& p) const;

    /// Samples at() at every node of `canvas`.
    MetricField toGrid(const GridGeometry& canvas) const;
    /// A canvas covering the mesh's bounding box: spacing `spacing` when positive, else half the
    /// finest metric size (min over vertices of 1/sqrt(l2)), but at least 1/2048 and at most
    /// 1/256 of the longer side of the box.
    GridGeometry canvasFor(double spacing = 0) const;

private:
    void buildLocator();
    TriMesh mesh_;
    std::vector<Tensor2> tensors_, logs_;
    // Uniform buckets over the bounding box: triangles by bounding box, vertices by position.
    Point2 lo_{0, 0};
    double cell_ = 1;
    int nx_ = 0, ny_ = 0;
    std::vector<int> triStart_, triList_, vertStart_, vertList_;
};

}  // namespace riemesh::core
