#pragma once
/// \file metric_ops.hpp
/// Metric design: intersection, gradation, recovered Hessians, Lp-optimal normalisation and the
/// metric implied by a mesh, on grid metrics (MetricField) and metrics on meshes (MeshMetric).
/// docs/design.md "Metric operations" gives the formulas and the papers.

#include "riemesh/core/mesh_metric.hpp"
#include "riemesh/core/metric_field.hpp"

#include <array>
#include <limits>
#include <vector>

namespace riemesh::core {

/// The intersection of two metrics by simultaneous reduction: in the basis where both are
/// diagonal, the larger eigenvalue of each axis (the finer size in every direction). Its unit
/// ball is the largest ellipse inside both unit balls' intersection with the same axes.
Tensor2 intersectMetrics(const Tensor2& a, const Tensor2& b);
/// Node by node; throws InputError unless both grids have the same geometry.
MetricField intersectMetrics(const MetricField& a, const MetricField& b);
/// Vertex by vertex; throws InputError unless both have as many vertices.
MeshMetric intersectMetrics(const MeshMetric& a, const MeshMetric& b);

/// Why gradation stopped.
enum class GradationStop { Converged, MaxSweeps };

struct GradationOptions {
    double beta = 1.5;   ///< size growth bound: sizes grow by at most a factor (1 + l ln beta) over a metric length l
    int maxSweeps = 50;  ///< sweeps over the edges (each edge in both directions; forward and backward in turn)
    double relativeTolerance = 1e-9;  ///< a tensor counts as changed when an eigenvalue grows by more than this
};

struct GradationStats {
    int sweeps = 0;                  ///< sweeps run
    std::size_t changedTensors = 0;  ///< tensors the gradation made finer
    GradationStop stop = GradationStop::Converged;
};

/// Gradation along edges (a, b) of points `pos` (Alauzet's metric-space size gradation): for
/// every edge, M(b) <- M(b) ∩ (1 + l ln beta)^-2 M(a) with l = |ab|_M(a), and the same from b to
/// a, swept until nothing changes. Only makes metrics finer.
GradationStats gradeTensors(const std::vector<Point2>& pos, const std::vector<std::array<int, 2>>& edges,
                            std::vector<Tensor2>& tensors, const GradationOptions& options = {});

struct GradedMeshMetric {
    MeshMetric metric;
    GradationStats stats;
};
struct GradedMetricField {
    MetricField metric;
    GradationStats stats;
};
/// Gradation along the mesh's edges.
GradedMeshMetric gradeMetric(const MeshMetric& metric, const GradationOptions& options = {});
/// Gradation along the grid's edges (horizontal, vertical and both diagonals).
GradedMetricField gradeMetric(const MetricField& metric, const GradationOptions& options = {});

/// The unique edges of a mesh, smaller index first.
std::vector<std::array<int, 2>> meshEdges(const TriMesh& mesh);

/// Gradient and Hessian of a scalar field at each vertex or node.
struct RecoveredDerivatives {
    std::vector<Point2> gradient;
    std::vector<Tensor2> hessian;  ///< symmetric, not necessarily positive definite
};

/// Least-squares quadratic fit on vertex patches: at vertex v, u(x) ~ u_v + g.(x - x_v) +
/// (x - x_v)^T H (x - x_v) / 2 fitted to the values of its neighbours (the 1-ring, grown to the
/// next rings, up to the 4-ring, while it has fewer than 6 vertices). Exact for quadratic fields. `values` has one entry
/// per vertex; throws InputError when the sizes differ or a patch is degenerate.
RecoveredDerivatives recoverDerivatives(const TriMesh& mesh, const std::vector<double>& values);
/// Central differences on a grid (one-sided next to the border); exact for quadratic fields.
RecoveredDerivatives recoverDerivatives(const Grid2<double>& field);

/// |H| = R diag(clamp(|l_i|, minEigenvalue, maxEigenvalue)) R^T: the absolute value of a
/// symmetric tensor with eigenvalue floor and ceiling (SPD when minEigenvalue > 0).
Tensor2 absoluteHessian(const Tensor2& h, double minEigenvalue, double maxEigenvalue);

struct LpMetricOptions {
    double p = 2;                                           ///< Lp norm of the interpolation error (p >= 1)
    double vertices = 1000;                                 ///< target number of vertices N (see the complexity below)
    double hmin = 0;                                        ///< smallest allowed size, physical units (0 = none)
    double hmax = std::numeric_limits<double>::infinity();  ///< largest allowed size, physical units
    double maxAnisotropy = std::numeric_limits<double>::infinity();  ///< cap on sqrt(l2 / l1) (>= 1)
    double relativeFloor = 1e-10;  ///< |H|'s eigenvalues are at least this times its largest
    /// Target Lp norm of the interpolation error (units of the field times length^(2/p)); > 0
    /// normalises to it (lpInterpolationError of the result) instead of to `vertices`.
    double error = 0;
};

/// Lp-optimal metric of Loseille and Alauzet's continuous mesh model:
/// M = D_N det(|H|)^(-1/(2p+2)) |H|, with D_N chosen so that the complexity C = integral of
/// sqrt(det M) is N sqrt(3) / 2 (a unit mesh of equilateral triangles has about 2 C / sqrt(3)
/// vertices), or with options.error > 0 so that lpInterpolationError is that error (throws
/// InputError when hmin keeps it above), then sizes clamped to [hmin, hmax] and the anisotropy capped (the smaller eigenvalue raised). `area` holds the area each tensor stands for
/// (vertex area of a mesh, spacing^2 on a grid).
std::vector<Tensor2> lpMetric(const std::vector<Tensor2>& hessians, const std::vector<double>& area,
                              const LpMetricOptions& options = {});
/// The continuous mesh model's Lp norm of the linear interpolation error of a field with
/// Hessians `hessians` on a unit mesh of `metric` (one tensor and one area per point):
/// (sum_i area_i (k_p tr(|H_i| M_i^-1))^p)^(1/p). On a unit equilateral triangle of a constant
/// metric the error of a quadratic with M^-1/2 |H| M^-1/2 = l Id is (l / 2) sum_{i<j} b_i b_j
/// (b the barycentric coordinates), so k_p = (mean over the triangle of (sum_{i<j} b_i b_j)^p)^(1/p) / 4
/// (k_1 = 1/16, k_2 = 1 / (4 sqrt 15)); for other tensors tr(|H| M^-1) / 2 is the orientation
/// average. For the Lp-optimal metric this is exact in the model and, for a given p, proportional
/// to 1 / N: with I = integral of det(|H|)^(p/(2p+2)), C = D_N I and E = 2 k_p I^((p+1)/p) / C.
double lpInterpolationError(const std::vector<Tensor2>& hessians, const std::vector<Tensor2>& metric,
                            const std::vector<double>& area, double p);
/// k_p of lpInterpolationError (p >= 1).
double lpErrorConstant(double p);
/// On a mesh: the Hessians of `values` recovered and normalised.
MeshMetric lpMetric(const TriMesh& mesh, const std::vector<double>& values, const LpMetricOptions& options = {});
/// On a grid.
MetricField lpMetric(const Grid2<double>& field, const LpMetricOptions& options = {});

/// Complexity C = integral of sqrt(det M) (P1 vertex areas on a mesh, node cells on a grid).
double metricComplexity(const MeshMetric& metric);
double metricComplexity(const MetricField& metric);
/// Directed edges whose reverse is not in the mesh: its boundary, with the mesh on the left.
std::vector<std::array<int, 2>> boundaryEdges(const TriMesh& mesh);
/// Vertices a unit mesh of the metric `tensors` (one per vertex of `mesh`) has: 2 C / sqrt(3) +
/// B / 2, C the complexity and B the metric length of the mesh's boundary (each edge measured in
/// the mean of its end tensors). A unit mesh has about 4 C / sqrt(3) triangles and B boundary
/// vertices, and V = T / 2 + B / 2 + 1.
double predictedVertices(const TriMesh& mesh, const std::vector<Tensor2>& tensors);
/// The same with the mesh's vertexAreas and boundaryEdges given (computed once for many metrics).
double predictedVertices(const TriMesh& mesh, const std::vector<Tensor2>& tensors, const std::vector<double>& area,
                         const std::vector<std::array<int, 2>>& boundary);
/// Area of each vertex: a third of the area of every triangle around it.
std::vector<double> vertexAreas(const TriMesh& mesh);

/// The metric implied by a mesh: per triangle the tensor for which its three edges have
/// length 1, and at each vertex the area-weighted log-Euclidean mean of its triangles' tensors.
/// A mesh is a unit mesh of its implied metric. Throws InputError for a degenerate triangle.
MeshMetric impliedMetric(const TriMesh& mesh);
/// The implied tensor of one triangle (edges of metric length 1).
Tensor2 impliedTensor(const Point2& a, const Point2& b, const Point2& c);

}  // namespace riemesh::core
