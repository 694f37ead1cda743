#include "riemesh/core/error.hpp"
#include "riemesh/core/metric_ops.hpp"

#include "square_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace riemesh::core;

using riemesh::test::squareMesh;

namespace {

Tensor2 randomTensor(std::mt19937& rng) {
    std::uniform_real_distribution<double> logL(-4, 4), angle(-M_PI, M_PI);
    return Tensor2::fromEigen(std::exp(logL(rng)), std::exp(logL(rng)), angle(rng));
}

double relDiff(const Tensor2& a, const Tensor2& b) {
    const Tensor2 d = a - b;
    return std::sqrt(d.m11 * d.m11 + 2 * d.m12 * d.m12 + d.m22 * d.m22) /
           std::sqrt(a.m11 * a.m11 + 2 * a.m12 * a.m12 + a.m22 * a.m22);
}

/// Smallest eigenvalue of a^{-1/2} b a^{-1/2}: b >= s a in the SPD order.
double smallestRatio(const Tensor2& a, const Tensor2& b) {
    const Eigen::Matrix2d h = a.sqrt().inverse().matrix();
    return Tensor2::fromMatrix(h * b.matrix() * h).eigen().l1;
}

}  // namespace

TEST(MetricOps, IntersectionIsCommutativeIdempotentAndInsideBoth) {
    std::mt19937 rng(7);
    for (int k = 0; k < 500; ++k) {
        const Tensor2 a = randomTensor(rng), b = randomTensor(rng);
        const Tensor2 ab = intersectMetrics(a, b), ba = intersectMetrics(b, a);
        EXPECT_LT(relDiff(ab, ba), 1e-9);
        EXPECT_LT(relDiff(intersectMetrics(a, a), a), 1e-12);
        // Unit ball of ab inside both: ab >= a and ab >= b, with equality in some direction.
        EXPECT_GT(smallestRatio(a, ab), 1 - 1e-9);
        EXPECT_GT(smallestRatio(b, ab), 1 - 1e-9);
        EXPECT_LT(std::min(smallestRatio(a, ab), smallestRatio(b, ab)), 1 + 1e-9);
        // The finer metric wins outright: a ∩ (a + b) = a + b.
        EXPECT_LT(relDiff(intersectMetrics(a, a + b), a + b), 1e-9);
    }
    // Same axes: the larger eigenvalue per axis.
    EXPECT_LT(relDiff(intersectMetrics(Tensor2(4, 0, 1), Tensor2(1, 0, 9)), Tensor2(4, 0, 9)), 1e-14);
}

TEST(MetricOps, IntersectionOfFieldsAndMeshMetrics) {
    GridGeometry g{3, 2, {0, 0}, 1.0};
    const MetricField a = MetricField::constant(g, {4, 0, 1}), b = MetricField::constant(g, {1, 0, 9});
    EXPECT_LT(relDiff(intersectMetrics(a, b).node(4), Tensor2(4, 0, 9)), 1e-14);
    GridGeometry other = g;
    other.spacing = 2;
    EXPECT_THROW(intersectMetrics(a, MetricField::constant(other, {1, 0, 1})), InputError);
    const TriMesh mesh = squareMesh(2);
    const MeshMetric ma(mesh, std::vector<Tensor2>(9, {4, 0, 1})), mb(mesh, std::vector<Tensor2>(9, {1, 0, 9}));
    EXPECT_LT(relDiff(intersectMetrics(ma, mb).vertex(3), Tensor2(4, 0, 9)), 1e-14);
}

namespace {

/// Every edge satisfies the gradation bound in both directions: M(q) >= (1 + l ln beta)^-2 M(p).
void expectGraded(const std::vector<Point2>& pos, const std::vector<std::array<int, 2>>& edges,
                  const std::vector<Tensor2>& t, double beta, double tol) {
    for (const auto& [a, b] : edges)
        for (const auto& [p, q] : {std::pair{a, b}, {b, a}}) {
            const Tensor2& mp = t[std::size_t(p)];
            const double eta = 1 + mp.norm(pos[std::size_t(q)] - pos[std::size_t(p)]) * std::log(beta);
            ASSERT_GT(smallestRatio(mp, t[std::size_t(q)]) * eta * eta, 1 - tol) << p << " -> " << q;
        }
}

}  // namespace

TEST(MetricOps, GradationLeavesAGradedMetricAndBoundsEveryEdge) {
    const TriMesh mesh = squareMesh(12, 0.3);
    // A smooth metric already within the bound is left exactly as it is.
    std::vector<Tensor2> smooth;
    for (const Point2& p : mesh.vertices) smooth.push_back(Tensor2::fromSizes(0.2 + 0.01 * p.x(), 0.3, 0.1 * p.y()));
    const GradedMeshMetric same = gradeMetric(MeshMetric(mesh, smooth), {.beta = 1.5});
    EXPECT_EQ(same.stats.changedTensors, 0u);
    EXPECT_EQ(same.stats.stop, GradationStop::Converged);
    EXPECT_EQ(same.metric.tensors(), smooth);
    // Random sizes over 4 orders of magnitude: after gradation every edge is within the bound,
    // the result is finer than the input, and grading it again changes nothing.
    std::mt19937 rng(3);
    std::vector<Tensor2> wild;
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) wild.push_back(randomTensor(rng));
    const GradedMeshMetric g = gradeMetric(MeshMetric(mesh, wild), {.beta = 1.3});
    EXPECT_EQ(g.stats.stop, GradationStop::Converged);
    EXPECT_GT(g.stats.changedTensors, 10u);
    expectGraded(mesh.vertices, meshEdges(mesh), g.metric.tensors(), 1.3, 1e-6);
    for (std::size_t v = 0; v < wild.size(); ++v) EXPECT_GT(smallestRatio(wild[v], g.metric.vertex(v)), 1 - 1e-9);
    EXPECT_EQ(gradeMetric(g.metric, {.beta = 1.3}).stats.changedTensors, 0u);
    EXPECT_THROW(gradeMetric(MeshMetric(mesh, wild), {.beta = 1}), InputError);
}

namespace {

/// The plain gradation: every edge visited in every sweep, forward and backward in turn, until
/// a sweep changes nothing (the same update and tolerance as gradeTensors).
std::vector<Tensor2> gradedByFullSweeps(const std::vector<Point2>& pos, const std::vector<std::array<int, 2>>& edges,
                                        std::vector<Tensor2> t, double beta, double tol) {
    const auto grow = [&](std::size_t p, std::size_t q) {
        const double eta = 1 + t[p].norm(pos[q] - pos[p]) * std::log(beta);
        const Tensor2 n = intersectMetrics(t[q], t[p] * (1 / (eta * eta)));
        const Tensor2 d = n - t[q];
        const auto frob = [](const Tensor2& x) { return std::sqrt(x.m11 * x.m11 + 2 * x.m12 * x.m12 + x.m22 * x.m22); };
        if (frob(d) <= tol * frob(t[q])) return false;
        t[q] = n;
        return true;
    };
    for (int sweep = 1;; ++sweep) {
        bool any = false;
        for (std::size_t k = 0; k < edges.size(); ++k) {
            const auto& [a, b] = edges[sweep % 2 == 1 ? k : edges.size() - 1 - k];
            any |= grow(std::size_t(a), std::size_t(b));
            any |= grow(std::size_t(b), std::size_t(a));
        }
        if (!any) return t;
    }
}

}  // namespace

TEST(MetricOps, GradationSkipsOnlyEdgesThatCannotChangeAndSweepsBothWays) {
    // Skipping the edges whose ends did not change since their last visit gives exactly the
    // tensors of full sweeps.
    const TriMesh mesh = squareMesh(15, 0.3);
    std::mt19937 rng(11);
    std::vector<Tensor2> wild;
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) wild.push_back(randomTensor(rng));
    const std::vector<std::array<int, 2>> edges = meshEdges(mesh);
    std::vector<Tensor2> graded = wild;
    const GradationStats s = gradeTensors(mesh.vertices, edges, graded, {.beta = 1.3});
    EXPECT_EQ(s.stop, GradationStop::Converged);
    EXPECT_EQ(graded, gradedByFullSweeps(mesh.vertices, edges, wild, 1.3, 1e-9));
    // A fine size at the end of a chain whose edges run the other way reaches the start in the
    // second (backward) sweep, not one edge per sweep.
    std::vector<Point2> chain;
    std::vector<std::array<int, 2>> links;
    for (int i = 0; i < 200; ++i) {
        chain.push_back({0.01 * i, 0});
        if (i > 0) links.push_back({i - 1, i});
    }
    std::vector<Tensor2> sizes(chain.size(), Tensor2::isotropic(1));
    sizes.back() = Tensor2::isotropic(1e6);
    const GradationStats c = gradeTensors(chain, links, sizes, {.beta = 1.5, .maxSweeps = 4});
    EXPECT_EQ(c.stop, GradationStop::Converged);
    EXPECT_GT(sizes.front().m11, 1.0 + 1e-6);
    expectGraded(chain, links, sizes, 1.5, 1e-6);
}

TEST(MetricOps, GradationOnAGrid) {
    GridGeometry geo{20, 15, {0, 0}, 0.1};
    Grid2<Tensor2> t(geo, Tensor2::isotropic(1));
    t(7, 9) = Tensor2::fromSizes(0.001, 0.01, 0.4);  // a spike of fine size
    const GradedMetricField g = gradeMetric(MetricField(t), {.beta = 2});
    std::vector<Point2> pos;
    std::vector<Tensor2> out;
    for (std::size_t i = 0; i < geo.size(); ++i) {
        pos.push_back(geo.position(i));
        out.push_back(g.metric.node(i));
    }
    std::vector<std::array<int, 2>> edges;
    for (int r = 0; r < geo.height; ++r)
        for (int c = 0; c + 1 < geo.width; ++c) edges.push_back({int(geo.index(r, c)), int(geo.index(r, c + 1))});
    expectGraded(pos, edges, out, 2, 1e-6);
    EXPECT_EQ(g.metric.node(7, 9), t(7, 9));          // the finest tensor is kept
    EXPECT_GT(g.metric.node(7, 10).eigen().l2, 100);  // its neighbours are made finer
}

TEST(MetricOps, HessianOfAQuadraticIsExact) {
    const TriMesh mesh = squareMesh(6, 0.35, 5);
    const auto u = [](const Point2& p) {
        return 3 + 2 * p.x() - p.y() + 0.5 * 5 * p.x() * p.x() - 1.5 * p.x() * p.y() + 0.5 * 0.7 * p.y() * p.y();
    };
    std::vector<double> values;
    for (const Point2& p : mesh.vertices) values.push_back(u(p));
    const RecoveredDerivatives d = recoverDerivatives(mesh, values);
    for (std::size_t v = 0; v < values.size(); ++v) {
        const Point2& p = mesh.vertices[v];
        EXPECT_LT(relDiff(d.hessian[v], Tensor2(5, -1.5, 0.7)), 1e-9) << v;
        EXPECT_NEAR(d.gradient[v].x(), 2 + 5 * p.x() - 1.5 * p.y(), 1e-9);
        EXPECT_NEAR(d.gradient[v].y(), -1 - 1.5 * p.x() + 0.7 * p.y(), 1e-9);
    }
    GridGeometry geo{9, 7, {-1, 0.5}, 0.25};
    Grid2<double> f(geo);
    for (std::size_t i = 0; i < geo.size(); ++i) f[i] = u(geo.position(i));
    const RecoveredDerivatives dg = recoverDerivatives(f);
    for (std::size_t i = 0; i < geo.size(); ++i) {
        EXPECT_LT(relDiff(dg.hessian[i], Tensor2(5, -1.5, 0.7)), 1e-9) << i;
        EXPECT_NEAR(dg.gradient[i].x(), 2 + 5 * geo.position(i).x() - 1.5 * geo.position(i).y(), 1e-9);
    }
    EXPECT_THROW(recoverDerivatives(mesh, std::vector<double>(3)), InputError);
}

TEST(MetricOps, AbsoluteHessianClampsEigenvalues) {
    const Tensor2 h = Tensor2::fromEigen(-8, 0.001, 0.3);
    const TensorEigen e = absoluteHessian(h, 0.01, 5).eigen();
    EXPECT_NEAR(e.l1, 0.01, 1e-12);
    EXPECT_NEAR(e.l2, 5, 1e-12);
}

TEST(MetricOps, LpMetricHitsTheComplexityAndFollowsTheFormula) {
    const TriMesh mesh = squareMesh(10, 0.3, 9);
    std::vector<double> values;
    for (const Point2& p : mesh.vertices) values.push_back(std::exp(2 * p.x()) + 3 * p.y() * p.y());
    for (double p : {1.0, 2.0, 4.0}) {
        const MeshMetric m = lpMetric(mesh, values, {.p = p, .vertices = 2000});
        EXPECT_NEAR(metricComplexity(m), 2000 * std::sqrt(3.0) / 2, 1e-3);
        // M / |H| is the scalar D det(|H|)^(-1/(2p+2)) at every vertex.
        const RecoveredDerivatives d = recoverDerivatives(mesh, values);
        const Tensor2 h0 = absoluteHessian(d.hessian[0], 0, 1e300), h1 = absoluteHessian(d.hessian[50], 0, 1e300);
        const double s0 = m.vertex(0).m11 / h0.m11, s1 = m.vertex(50).m11 / h1.m11;
        EXPECT_NEAR(s0 / s1, std::pow(h0.det() / h1.det(), -1 / (2 * p + 2)), 1e-9 * s0 / s1);
    }
    // Size bounds hold and the complexity is still met.
    const MeshMetric b = lpMetric(mesh, values, {.vertices = 500, .hmin = 0.03, .hmax = 0.08});
    for (const Tensor2& t : b.tensors()) {
        EXPECT_LE(t.eigen().l2, 1 / (0.03 * 0.03) * (1 + 1e-9));
        EXPECT_GE(t.eigen().l1, 1 / (0.08 * 0.08) * (1 - 1e-9));
    }
    EXPECT_NEAR(metricComplexity(b), 500 * std::sqrt(3.0) / 2, 1e-3);
    const MeshMetric capped = lpMetric(mesh, values, {.vertices = 500, .maxAnisotropy = 2});
    for (const Tensor2& t : capped.tensors()) EXPECT_LE(t.anisotropy(), 2 * (1 + 1e-9));
    EXPECT_NEAR(metricComplexity(capped), 500 * std::sqrt(3.0) / 2, 1e-3);
    // On a grid: a quadratic has a constant Hessian, so the metric is c |H| everywhere.
    GridGeometry geo{11, 11, {0, 0}, 0.1};
    Grid2<double> f(geo);
    for (std::size_t i = 0; i < geo.size(); ++i)
        f[i] = 4 * geo.position(i).x() * geo.position(i).x() + geo.position(i).y() * geo.position(i).y();
    const MetricField g = lpMetric(f, {.vertices = 300});
    EXPECT_NEAR(metricComplexity(g), 300 * std::sqrt(3.0) / 2, 1e-3);
    const double c = 300 * std::sqrt(3.0) / 2;  // area 1: sqrt(det M) = c
    EXPECT_LT(relDiff(g.node(17), Tensor2(8, 0, 2) * (c / 4)), 1e-9);
}

TEST(MetricOps, AMeshIsAUnitMeshOfItsImpliedMetric) {
    const Point2 a(0.1, 0.2), b(0.5, 0.25), c(0.2, 0.9);
    const Tensor2 t = impliedTensor(a, b, c);
    EXPECT_NEAR(t.norm(b - a), 1, 1e-12);
    EXPECT_NEAR(t.norm(c - b), 1, 1e-12);
    EXPECT_NEAR(t.norm(a - c), 1, 1e-12);
    // All triangles of the split-square mesh have the same shape: every vertex gets their tensor.
    const TriMesh mesh = squareMesh(5);
    const MeshMetric m = impliedMetric(mesh);
    const Tensor2 k = impliedTensor(mesh.vertices[0], mesh.vertices[1], mesh.vertices[7]);
    for (const Tensor2& v : m.tensors()) EXPECT_LT(relDiff(v, k), 1e-12);
    EXPECT_NEAR(metricComplexity(m), 50 * std::sqrt(3.0) / 4, 1e-9);  // 50 unit equilateral triangles
    EXPECT_THROW(impliedTensor(a, b, a + 2 * (b - a)), InputError);
}

namespace {

/// Lp norm of u - (its linear interpolant) over triangle abc for u(x) = x^T H x / 2, by the
/// midpoint rule on k^2 sub-triangles.
double triangleLpError(const Point2& a, const Point2& b, const Point2& c, const Tensor2& h, double p, int k = 300) {
    const auto u = [&](const Point2& x) { return 0.5 * h.dot(x, x); };
    const double area = 0.5 * std::abs(orient2d(a, b, c));
    double sum = 0;
    int n = 0;
    for (int i = 0; i < k; ++i)
        for (int j = 0; i + j < k; ++j)
            for (int up = 0; up < 2; ++up) {
                if (up && i + j == k - 1) continue;
                const double s = (i + (up ? 2.0 : 1.0) / 3) / k, t = (j + (up ? 2.0 : 1.0) / 3) / k;
                const Point2 x = (1 - s - t) * a + s * b + t * c;
                sum += std::pow(std::abs(u(x) - ((1 - s - t) * u(a) + s * u(b) + t * u(c))), p);
                ++n;
            }
    return std::pow(area * sum / n, 1 / p);
}

}  // namespace

TEST(MetricOps, LpErrorConstantHasItsClosedForms) {
    EXPECT_NEAR(lpErrorConstant(1), 1.0 / 16, 1e-14);
    EXPECT_NEAR(lpErrorConstant(2), 1 / (4 * std::sqrt(15.0)), 1e-14);
    EXPECT_LT(lpErrorConstant(100), 1.0 / 12);  // tends to max (b1 b2 + b2 b3 + b3 b1) / 4 = 1/12
    EXPECT_GT(lpErrorConstant(100), lpErrorConstant(2));
    EXPECT_THROW(lpErrorConstant(0.5), InputError);
}

TEST(MetricOps, LpErrorModelIsExactOnAUnitTriangleOfAMetricAlignedWithTheHessian) {
    // A unit equilateral triangle of M = c H, in any orientation: the model is exact.
    const Tensor2 h = Tensor2::fromEigen(4, 100, 0.3), m = h * 50;
    const Eigen::Matrix2d back = m.sqrt().inverse().matrix();
    for (double turn : {0.0, 0.4, 1.3})
        for (double p : {1.0, 2.0, 3.5}) {
            Point2 q[3];
            for (int k = 0; k < 3; ++k) {
                const double t = turn + k * 2 * M_PI / 3;
                q[k] = back * Point2(std::cos(t), std::sin(t)) / std::sqrt(3.0);  // circumradius 1/sqrt(3): side 1
            }
            EXPECT_NEAR(m.norm(q[1] - q[0]), 1, 1e-12);
            const double area = 0.5 * std::abs(orient2d(q[0], q[1], q[2]));
            const double exact = triangleLpError(q[0], q[1], q[2], h, p);
            EXPECT_NEAR(lpInterpolationError({h}, {m}, {area}, p), exact, 2e-4 * exact) << "p " << p;
        }
}

TEST(MetricOps, LpMetricForATargetErrorReachesItAndTheErrorFallsLikeOneOverN) {
    const TriMesh mesh = squareMesh(10, 0.3, 9);
    std::vector<double> values;
    for (const Point2& p : mesh.vertices) values.push_back(std::exp(2 * p.x()) + 3 * p.y() * p.y());
    const RecoveredDerivatives d = recoverDerivatives(mesh, values);
    const std::vector<double> area = vertexAreas(mesh);
    for (double p : {1.0, 2.0}) {
        const MeshMetric m = lpMetric(mesh, values, {.p = p, .error = 1e-3});
        EXPECT_NEAR(lpInterpolationError(d.hessian, m.tensors(), area, p), 1e-3, 2e-7);
        // The same metric as the vertex target of its complexity.
        const MeshMetric n = lpMetric(mesh, values, {.p = p, .vertices = 2 * metricComplexity(m) / std::sqrt(3.0)});
        EXPECT_LT(relDiff(n.vertex(17), m.vertex(17)), 2e-4);
        const double e1 =
            lpInterpolationError(d.hessian, lpMetric(mesh, values, {.p = p, .vertices = 1000}).tensors(), area, p);
        const double e2 =
            lpInterpolationError(d.hessian, lpMetric(mesh, values, {.p = p, .vertices = 2000}).tensors(), area, p);
        EXPECT_NEAR(e1 / e2, 2, 1e-9);
    }
    // With a size bound: still reached where reachable; refused where hmin forbids it.
    const MeshMetric b = lpMetric(mesh, values, {.hmax = 0.05, .error = 1e-3});
    EXPECT_NEAR(lpInterpolationError(d.hessian, b.tensors(), area, 2), 1e-3, 2e-7);
    EXPECT_THROW(lpMetric(mesh, values, {.hmin = 0.2, .error = 1e-6}), InputError);
    // hmax everywhere already below the error: the coarsest metric.
    const MeshMetric coarse = lpMetric(mesh, values, {.hmax = 0.01, .error = 10});
    EXPECT_NEAR(coarse.vertex(3).eigen().l1, 1e4, 1e-6);
}

TEST(MetricOps, PredictedVerticesCountTheInsideAndTheBoundary) {
    // Sizes h = 0.1 on the unit square: C = 100 and the boundary is 40 long in the metric.
    const TriMesh mesh = squareMesh(6, 0.3);
    const std::vector<Tensor2> t(mesh.vertices.size(), Tensor2::isotropic(10));
    EXPECT_NEAR(predictedVertices(mesh, t), 200 / std::sqrt(3.0) + 20, 1e-9);
    const std::vector<std::array<int, 2>> b = boundaryEdges(mesh);
    ASSERT_EQ(b.size(), 24u);
    const Point2 centre(0.5, 0.5);
    for (const auto& [p, q] : b)
        EXPECT_GT(orient2d(mesh.vertices[std::size_t(p)], mesh.vertices[std::size_t(q)], centre), 0);
    EXPECT_THROW(predictedVertices(mesh, {Tensor2::isotropic(1)}), InputError);
}
