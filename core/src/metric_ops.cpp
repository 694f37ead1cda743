#include "riemesh/core/metric_ops.hpp"

#include "riemesh/core/error.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <utility>

namespace riemesh::core {

namespace {

/// The spectral max(S, Id) of a symmetric S (eigenvalues below 1 raised to 1, same
/// eigenvectors), without trigonometry: with eigenvalues s1 <= s2 and 1 between them, Id plus
/// (s2 - 1) times the projector (S - s1 Id) / (s2 - s1) onto the eigenvector of s2.
Tensor2 atLeastIdentity(const Tensor2& s) {
    const double half = 0.5 * (s.m11 + s.m22), rad = std::hypot(0.5 * (s.m11 - s.m22), s.m12);
    const double s1 = half - rad, s2 = half + rad;
    if (s1 >= 1) return s;
    if (s2 <= 1) return Tensor2::identity();
    const double f = (s2 - 1) / (s2 - s1);
    return {1 + f * (s.m11 - s1), f * s.m12, 1 + f * (s.m22 - s1)};
}

}  // namespace

Tensor2 intersectMetrics(const Tensor2& a, const Tensor2& b) {
    // In the basis of a^{-1/2}: a becomes Id, b becomes S; keep the larger of 1 and S's eigenvalues.
    const Eigen::Matrix2d h = a.sqrt().matrix();
    const Eigen::Matrix2d hi = h.inverse();
    const Tensor2 d = atLeastIdentity(Tensor2::fromMatrix(hi * b.matrix() * hi));
    return Tensor2::fromMatrix(h * d.matrix() * h);
}

MetricField intersectMetrics(const MetricField& a, const MetricField& b) {
    const GridGeometry &ga = a.geometry(), &gb = b.geometry();
    if (ga.width != gb.width || ga.height != gb.height || ga.origin != gb.origin || ga.spacing != gb.spacing)
        throw InputError("metric intersection: the two grid metrics have different node grids");
    Grid2<Tensor2> t(ga);
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = intersectMetrics(a.node(i), b.node(i));
    return MetricField(std::move(t));
}

MeshMetric intersectMetrics(const MeshMetric& a, const MeshMetric& b) {
    if (a.tensors().size() != b.tensors().size())
        throw InputError("metric intersection: the metrics have " + std::to_string(a.tensors().size()) + " and " +
                         std::to_string(b.tensors().size()) + " vertices");
    std::vector<Tensor2> t(a.tensors().size());
    for (std::size_t v = 0; v < t.size(); ++v) t[v] = intersectMetrics(a.vertex(v), b.vertex(v));
    return MeshMetric(a.mesh(), std::move(t), "metric intersection");
}

namespace {

double frobenius(const Tensor2& t) { return std::sqrt(t.m11 * t.m11 + 2 * t.m12 * t.m12 + t.m22 * t.m22); }

/// M(q) <- M(q) ∩ grown M(p); true when M(q) changed by more than the tolerance.
bool growInto(const Point2& p, const Point2& q, const Tensor2& mp, Tensor2& mq, double logBeta, double tol) {
    const double eta = 1 + mp.norm(q - p) * logBeta;
    const Tensor2 grown = mp * (1 / (eta * eta));
    // Already finer than the grown M(p) in every direction (M(q) - grown is positive
    // semi-definite): the intersection is M(q) itself, so skip computing it.
    const Tensor2 gap = mq - grown;
    if (gap.m11 >= 0 && gap.m22 >= 0 && gap.m11 * gap.m22 >= gap.m12 * gap.m12) return false;
    const Tensor2 n = intersectMetrics(mq, grown);
    if (frobenius(n - mq) <= tol * frobenius(mq)) return false;
    mq = n;
    return true;
}

}  // namespace

GradationStats gradeTensors(const std::vector<Point2>& pos, const std::vector<std::array<int, 2>>& edges,
                            std::vector<Tensor2>& t, const GradationOptions& o) {
    if (!(o.beta > 1) || !std::isfinite(o.beta))
        throw InputError("gradation: beta must be a finite number > 1, got " + std::to_string(o.beta));
    if (pos.size() != t.size()) throw InputError("gradation: one tensor per point is needed");
    const double logBeta = std::log(o.beta);
    // Gauss-Seidel sweeps over the edges, forward and backward in turn (a size constraint then
    // travels across the whole mesh in one or two sweeps whatever the edge order), skipping an
    // edge when neither end changed since it was last visited (it would change nothing). Times
    // are visit counters from 1: lastChange[v] when t[v] last changed (0 = never), lastVisit[e]
    // when e was.
    std::vector<std::size_t> lastChange(t.size(), 0), lastVisit(edges.size(), 0);
    std::size_t clock = 0;
    GradationStats s;
    s.stop = GradationStop::MaxSweeps;
    for (s.sweeps = 1; s.sweeps <= o.maxSweeps; ++s.sweeps) {
        bool any = false;
        for (std::size_t k = 0; k < edges.size(); ++k) {
            const std::size_t e = s.sweeps % 2 == 1 ? k : edges.size() - 1 - k;
            const std::size_t ia = std::size_t(edges[e][0]), ib = std::size_t(edges[e][1]);
            if (s.sweeps > 1 && std::max(lastChange[ia], lastChange[ib]) < lastVisit[e]) continue;
            lastVisit[e] = ++clock;
            if (growInto(pos[ia], pos[ib], t[ia], t[ib], logBeta, o.relativeTolerance)) {
                any = true;
                lastChange[ib] = clock;
            }
            if (growInto(pos[ib], pos[ia], t[ib], t[ia], logBeta, o.relativeTolerance)) {
                any = true;
                lastChange[ia] = clock;
            }
        }
        if (!any) {
            s.stop = GradationStop::Converged;
            break;
        }
    }
    s.sweeps = std::min(s.sweeps, o.maxSweeps);
    s.changedTensors = t.size() - std::size_t(std::count(lastChange.begin(), lastChange.end(), std::size_t(0)));
    return s;
}

std::vector<std::array<int, 2>> meshEdges(const TriMesh& mesh) {
    // Each side bucketed by its smaller end (a counting sort), each bucket sorted and made
    // unique: the edges come out in lexicographic order, as a sort of all sides would give.
    const std::size_t n = mesh.vertices.size();
    std::vector<int> start(n + 1, 0), to(3 * mesh.triangles.size());
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) ++start[std::size_t(std::min(t[k], t[(k + 1) % 3])) + 1];
    for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) {
            const int a = t[k], b = t[(k + 1) % 3];
            to[std::size_t(fill[std::size_t(std::min(a, b))]++)] = std::max(a, b);
        }
    std::vector<std::array<int, 2>> e;
    e.reserve(to.size() / 2 + n);
    for (std::size_t a = 0; a < n; ++a) {
        const auto first = to.begin() + start[a], last = to.begin() + start[a + 1];
        std::sort(first, last);
        for (auto it = first; it != last; ++it)
            if (it == first || *it != *(it - 1)) e.push_back({int(a), *it});
    }
    return e;
}

GradedMeshMetric gradeMetric(const MeshMetric& metric, const GradationOptions& options) {
    std::vector<Tensor2> t = metric.tensors();
    const GradationStats s = gradeTensors(metric.mesh().vertices, meshEdges(metric.mesh()), t, options);
    return {MeshMetric(metric.mesh(), std::move(t), "graded metric"), s};
}

GradedMetricField gradeMetric(const MetricField& metric, const GradationOptions& options) {
    const GridGeometry& g = metric.geometry();
    std::vector<Point2> pos(g.size());
    std::vector<Tensor2> t(g.size());
    for (std::size_t i = 0; i < g.size(); ++i) {
        pos[i] = g.position(i);
        t[i] = metric.node(i);
    }
    std::vector<std::array<int, 2>> edges;
    for (int r = 0; r < g.height; ++r)
        for (int c = 0; c < g.width; ++c) {
            const int i = int(g.index(r, c));
            for (const auto& [dr, dc] : {std::pair{0, 1}, {1, 0}, {1, 1}, {1, -1}})
                if (g.inBounds(r + dr, c + dc)) edges.push_back({i, int(g.index(r + dr, c + dc))});
        }
    const GradationStats s = gradeTensors(pos, edges, t, options);
    Grid2<Tensor2> out(g);
    for (std::size_t i = 0; i < g.size(); ++i) out[i] = t[i];
    return {MetricField(std::move(out)), s};
}

Tensor2 absoluteHessian(const Tensor2& h, double minEigenvalue, double maxEigenvalue) {
    const TensorEigen e = h.eigen();
    const auto clamp = [&](double l) { return std::min(std::max(std::abs(l), minEigenvalue), maxEigenvalue); };
    return Tensor2::fromEigen(clamp(e.l1), clamp(e.l2), e.angleRad);
}

namespace {

/// Vertex neighbours of every vertex (sorted, without the vertex itself).
std::vector<std::vector<int>> vertexNeighbours(const TriMesh& mesh) {
    std::vector<std::vector<int>> nb(mesh.vertices.size());
    for (const auto& [a, b] : meshEdges(mesh)) {
        nb[std::size_t(a)].push_back(b);
        nb[std::size_t(b)].push_back(a);
    }
    return nb;
}

/// The patch of v: its 1-ring, grown ring by ring (at most 4 rings) while it has fewer than 6 vertices.
std::vector<int> patchOf(const std::vector<std::vector<int>>& nb, int v) {
    const std::vector<int>& p = nb[std::size_t(v)];  // sorted (from the sorted edge list)
    if (p.size() >= 6) return p;
    std::set<int> grown(p.begin(), p.end());
    for (int ring = 1; ring < 4 && grown.size() < 6; ++ring) {
        for (int w : std::vector<int>(grown.begin(), grown.end()))
            grown.insert(nb[std::size_t(w)].begin(), nb[std::size_t(w)].end());
        grown.erase(v);
    }
    return {grown.begin(), grown.end()};
}

}  // namespace

RecoveredDerivatives recoverDerivatives(const TriMesh& mesh, const std::vector<double>& values) {
    if (values.size() != mesh.vertices.size())
        throw InputError("Hessian recovery: " + std::to_string(values.size()) + " values for " +
                         std::to_string(mesh.vertices.size()) + " vertices");
    const auto nb = vertexNeighbours(mesh);
    RecoveredDerivatives r;
    r.gradient.resize(values.size());
    r.hessian.resize(values.size());
    for (int v = 0; v < int(values.size()); ++v) {
        const std::vector<int> patch = patchOf(nb, v);
        const Point2& x0 = mesh.vertices[std::size_t(v)];
        double h = 0;
        for (int w : patch) h = std::max(h, (mesh.vertices[std::size_t(w)] - x0).norm());
        // Least squares by the normal equations of the scaled monomials, each column equilibrated
        // (unit diagonal), so a stretched patch keeps its conditioning: the 5 x 5 system squares
        // only the condition of the patch's shape, not of its aspect ratio.
        Eigen::Matrix<double, 5, 5> ata = Eigen::Matrix<double, 5, 5>::Zero();
        Eigen::Matrix<double, 5, 1> atb = Eigen::Matrix<double, 5, 1>::Zero();
        for (int w : patch) {
            const Point2 d = (mesh.vertices[std::size_t(w)] - x0) / h;  // scaled for conditioning
            Eigen::Matrix<double, 5, 1> row;
            row << d.x(), d.y(), 0.5 * d.x() * d.x(), d.x() * d.y(), 0.5 * d.y() * d.y();
            ata.selfadjointView<Eigen::Lower>().rankUpdate(row);
            atb += (values[std::size_t(w)] - values[std::size_t(v)]) * row;
        }
        ata.triangularView<Eigen::StrictlyUpper>() = ata.transpose();
        const Eigen::Matrix<double, 5, 1> scale = ata.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
        const Eigen::ColPivHouseholderQR<Eigen::Matrix<double, 5, 5>> qr(scale.asDiagonal() * ata * scale.asDiagonal());
        if (patch.size() < 5 || qr.rank() < 5)
            throw InputError("Hessian recovery: the patch of vertex " + std::to_string(v) + " (" +
                             std::to_string(patch.size()) + " neighbours) cannot determine a quadratic");
        const Eigen::Matrix<double, 5, 1> c = scale.cwiseProduct(qr.solve(scale.cwiseProduct(atb)));
        r.gradient[std::size_t(v)] = Point2(c(0), c(1)) / h;
        r.hessian[std::size_t(v)] = Tensor2(c(2), c(3), c(4)) * (1 / (h * h));
    }
    return r;
}

RecoveredDerivatives recoverDerivatives(const Grid2<double>& f) {
    const GridGeometry& g = f.geometry();
    if (g.width < 3 || g.height < 3) throw InputError("Hessian recovery: the grid needs at least 3 x 3 nodes");
    const double h = g.spacing;
    const auto u = [&](int r, int c) { return f(r, c); };
    // First derivative along one axis at index i of n samples s(i): central, or one-sided of order 2.
    const auto d1 = [&](auto s, int i, int n) {
        if (i == 0) return (-3 * s(0) + 4 * s(1) - s(2)) / (2 * h);
        if (i == n - 1) return (3 * s(n - 1) - 4 * s(n - 2) + s(n - 3)) / (2 * h);
        return (s(i + 1) - s(i - 1)) / (2 * h);
    };
    RecoveredDerivatives r;
    r.gradient.resize(g.size());
    r.hessian.resize(g.size());
    for (int row = 0; row < g.height; ++row)
        for (int col = 0; col < g.width; ++col) {
            const std::size_t i = g.index(row, col);
            r.gradient[i] = {d1([&](int c) { return u(row, c); }, col, g.width),
                             d1([&](int q) { return u(q, col); }, row, g.height)};
            // Second derivatives at the nearest interior node (exact for quadratics).
            const int rr = std::clamp(row, 1, g.height - 2), cc = std::clamp(col, 1, g.width - 2);
            const double uxx = (u(rr, cc + 1) - 2 * u(rr, cc) + u(rr, cc - 1)) / (h * h);
            const double uyy = (u(rr + 1, cc) - 2 * u(rr, cc) + u(rr - 1, cc)) / (h * h);
            const double uxy =
                (u(rr + 1, cc + 1) - u(rr + 1, cc - 1) - u(rr - 1, cc + 1) + u(rr - 1, cc - 1)) / (4 * h * h);
            r.hessian[i] = {uxx, uxy, uyy};
        }
    return r;
}

namespace {

/// Gauss-Legendre nodes and weights on [0, 1] (Newton on the Legendre polynomial P_n).
std::vector<std::pair<double, double>> gaussLegendre01(int n) {
    std::vector<std::pair<double, double>> r;
    for (int i = 0; i < n; ++i) {
        double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)), dp = 1;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1, p1 = x;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (x * p1 - p0) / (x * x - 1);
            const double dx = p1 / dp;
            x -= dx;
            if (std::abs(dx) < 1e-15) break;
        }
        r.push_back({(x + 1) / 2, 1 / ((1 - x * x) * dp * dp)});  // weight 2 / ((1 - x^2) P'^2), halved
    }
    return r;
}

}  // namespace

double lpErrorConstant(double p) {
    if (!(p >= 1) || !std::isfinite(p)) throw InputError("Lp error: the norm p must be >= 1");
    // Mean of (b1 b2 + b2 b3 + b3 b1)^p over a triangle, by Gauss-Legendre on the collapsed
    // square (b1 = x, b2 = (1 - x) y, Jacobian 1 - x; the triangle's area is 1/2). The integrand
    // is at most 1/3 (at the centroid): the sum is taken of logarithms of 3 s, scaled by the
    // largest term, so that no term underflows for large p.
    static const std::vector<std::pair<double, double>> g = gaussLegendre01(24);
    std::vector<double> logTerms;
    logTerms.reserve(g.size() * g.size());
    for (const auto& [x, wx] : g)
        for (const auto& [y, wy] : g) {
            const double b1 = x, b2 = (1 - x) * y, b3 = 1 - b1 - b2;
            const double s = 3 * (b1 * b2 + b2 * b3 + b3 * b1);
            logTerms.push_back(std::log(wx * wy * (1 - x)) + p * std::log(s));
        }
    const double top = *std::max_element(logTerms.begin(), logTerms.end());
    double sum = 0;
    for (double t : logTerms) sum += std::exp(t - top);
    return std::exp((std::log(2 * sum) + top) / p) / 12;
}

double lpInterpolationError(const std::vector<Tensor2>& hessians, const std::vector<Tensor2>& metric,
                            const std::vector<double>& area, double p) {
    if (hessians.size() != metric.size() || hessians.size() != area.size())
        throw InputError("Lp error: one Hessian, tensor and area per point are needed");
    const double kp = lpErrorConstant(p);
    double sum = 0;
    for (std::size_t i = 0; i < hessians.size(); ++i) {
        const Eigen::Matrix2d h = absoluteHessian(hessians[i], 0, std::numeric_limits<double>::infinity()).matrix();
        sum += area[i] * std::pow(kp * (h * metric[i].matrix().inverse()).trace(), p);
    }
    return std::pow(sum, 1 / p);
}

namespace {

void checkLpOptions(const std::vector<Tensor2>& hessians, const std::vector<double>& area, const LpMetricOptions& o) {
    if (hessians.size() != area.size()) throw InputError("Lp metric: one area per Hessian is needed");
    if (!(o.p >= 1) || !std::isfinite(o.p)) throw InputError("Lp metric: the norm p must be >= 1");
    if (!(o.error >= 0) || !std::isfinite(o.error)) throw InputError("Lp metric: the target error must be > 0");
    if (o.error == 0 && (!(o.vertices >= 3) || !std::isfinite(o.vertices)))
        throw InputError("Lp metric: the vertex target must be >= 3");
    if (!(o.hmin >= 0) || !(o.hmax > o.hmin)) throw InputError("Lp metric: sizes need 0 <= hmin < hmax");
    if (!(o.maxAnisotropy >= 1)) throw InputError("Lp metric: maxAnisotropy must be >= 1");
}

}  // namespace

std::vector<Tensor2> lpMetric(const std::vector<Tensor2>& hessians, const std::vector<double>& area,
                              const LpMetricOptions& o) {
    checkLpOptions(hessians, area, o);
    double largest = 0;
    for (const Tensor2& h : hessians) {
        const TensorEigen e = h.eigen();
        largest = std::max({largest, std::abs(e.l1), std::abs(e.l2)});
    }
    if (!(largest > 0)) largest = 1;  // a linear field: every direction equally (un)important
    const double floor = o.relativeFloor * largest;
    // M_i = D s_i |H_i|, s_i = det(|H_i|)^(-1/(2p+2)): its eigen-decomposition, computed once.
    std::vector<TensorEigen> base(hessians.size());
    for (std::size_t i = 0; i < hessians.size(); ++i) {
        const Tensor2 a = absoluteHessian(hessians[i], floor, std::numeric_limits<double>::infinity());
        base[i] = (a * std::pow(a.det(), -1 / (2 * o.p + 2))).eigen();
    }
    const double lmin = std::isfinite(o.hmax) ? 1 / (o.hmax * o.hmax) : 0;
    const double lmax = o.hmin > 0 ? 1 / (o.hmin * o.hmin) : std::numeric_limits<double>::infinity();
    const double r2 = o.maxAnisotropy * o.maxAnisotropy;
    // The eigenvalues of M_i for the scale d, sizes clamped and the anisotropy capped.
    const auto eigenvalues = [&](std::size_t i, double d) {
        const double l1 = std::clamp(base[i].l1 * d, lmin, lmax), l2 = std::clamp(base[i].l2 * d, lmin, lmax);
        return std::pair{std::isfinite(r2) && l2 > r2 * l1 ? l2 / r2 : l1, l2};
    };
    std::vector<Tensor2> m(base.size());
    const auto build = [&](double d) {
        for (std::size_t i = 0; i < base.size(); ++i) {
            const auto [l1, l2] = eigenvalues(i, d);
            m[i] = Tensor2::fromEigen(l1, l2, base[i].angleRad);
        }
    };
    // The complexity for the scale d.
    const auto complexity = [&](double d) {
        double c = 0;
        for (std::size_t i = 0; i < base.size(); ++i) {
            const auto [l1, l2] = eigenvalues(i, d);
            c += area[i] * std::sqrt(l1 * l2);
        }
        if (!(c > 0)) throw InputError("Lp metric: the domain has no area");
        return c;
    };
    const auto scaled = [&](double d) {
        build(d);
        return complexity(d);
    };
    // D by fixed point: the size bounds change the complexity (and the error), so rescale until
    // it is the target. Without bounds both are proportional to D (the error to 1 / D): one step.
    double d = 1;
    if (o.error > 0) {
        double e = 0, previous = -1;
        for (int it = 0; it < 200; ++it) {
            scaled(d);
            e = lpInterpolationError(hessians, m, area, o.p);
            if (std::abs(e / o.error - 1) < 1e-4) return m;
            // The metric no longer follows D: every size at a bound. At hmax and accurate enough
            // (the coarsest metric allowed), or at hmin and not (cannot be reached); at hmax and
            // not accurate enough, a larger D will leave the bound.
            if (std::abs(e - previous) <= 1e-12 * e) {
                if (e < o.error) return m;
                if (std::all_of(m.begin(), m.end(),
                                [&](const Tensor2& t) { return t.eigen().l2 >= lmax * (1 - 1e-9); }))
                    break;
            }
            previous = e;
            d *= e / o.error;
        }
        throw InputError("Lp metric: the target error " + std::to_string(o.error) +
                         " cannot be reached within the size bounds (hmin " + std::to_string(o.hmin) + " gives " +
                         std::to_string(e) + ")");
    }
    const double target = o.vertices * std::sqrt(3.0) / 2;
    for (int it = 0; it < 30; ++it) {
        const double c = complexity(d);
        if (std::abs(c / target - 1) < 1e-6) break;
        d *= target / c;
    }
    build(d);
    return m;
}

std::vector<double> vertexAreas(const TriMesh& mesh) {
    std::vector<double> a(mesh.vertices.size(), 0);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        for (int v : mesh.triangles[t]) a[std::size_t(v)] += std::abs(mesh.doubleArea(t)) / 6;
    return a;
}

namespace {

/// Trapezoid weights of the grid nodes (spacing^2 inside, half on edges, a quarter at corners).
std::vector<double> nodeAreas(const GridGeometry& g) {
    std::vector<double> a(g.size());
    for (std::size_t i = 0; i < g.size(); ++i) {
        const int r = g.rowOf(i), c = g.colOf(i);
        a[i] = g.spacing * g.spacing * ((r == 0 || r == g.height - 1) ? 0.5 : 1) *
               ((c == 0 || c == g.width - 1) ? 0.5 : 1);
    }
    return a;
}

}  // namespace

MeshMetric lpMetric(const TriMesh& mesh, const std::vector<double>& values, const LpMetricOptions& options) {
    const RecoveredDerivatives d = recoverDerivatives(mesh, values);
    TriMesh plain = mesh;
    plain.attributeCount = 0;
    plain.attributes.clear();
    return MeshMetric(std::move(plain), lpMetric(d.hessian, vertexAreas(mesh), options), "Lp metric");
}

MetricField lpMetric(const Grid2<double>& field, const LpMetricOptions& options) {
    const RecoveredDerivatives d = recoverDerivatives(field);
    const std::vector<Tensor2> m = lpMetric(d.hessian, nodeAreas(field.geometry()), options);
    Grid2<Tensor2> t(field.geometry());
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = m[i];
    return MetricField(std::move(t));
}

double metricComplexity(const MeshMetric& metric) {
    const std::vector<double> a = vertexAreas(metric.mesh());
    double c = 0;
    for (std::size_t v = 0; v < a.size(); ++v) c += a[v] * std::sqrt(metric.vertex(v).det());
    return c;
}

std::vector<std::array<int, 2>> boundaryEdges(const TriMesh& mesh) {
    // The directed edges bucketed by their first vertex (counting sort, each bucket sorted):
    // (a, b) is on the boundary when b's bucket has no (b, a).
    const std::size_t n = mesh.vertices.size();
    std::vector<int> start(n + 1, 0), to(3 * mesh.triangles.size());
    for (const auto& t : mesh.triangles)
        for (int v : t) ++start[std::size_t(v) + 1];
    for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) to[std::size_t(fill[std::size_t(t[k])]++)] = t[(k + 1) % 3];
    for (std::size_t v = 0; v < n; ++v) std::sort(to.begin() + start[v], to.begin() + start[v + 1]);
    std::vector<std::array<int, 2>> out;
    for (std::size_t a = 0; a < n; ++a)
        for (int i = start[a]; i < start[a + 1]; ++i) {
            const int b = to[std::size_t(i)];
            if (!std::binary_search(to.begin() + start[std::size_t(b)], to.begin() + start[std::size_t(b) + 1], int(a)))
                out.push_back({int(a), b});
        }
    return out;
}

double predictedVertices(const TriMesh& mesh, const std::vector<Tensor2>& tensors) {
    return predictedVertices(mesh, tensors, vertexAreas(mesh), boundaryEdges(mesh));
}

double predictedVertices(const TriMesh& mesh, const std::vector<Tensor2>& tensors, const std::vector<double>& area,
                         const std::vector<std::array<int, 2>>& boundary) {
    if (tensors.size() != mesh.vertices.size() || area.size() != mesh.vertices.size())
        throw InputError("predicted vertices: " + std::to_string(tensors.size()) + " tensors and " +
                         std::to_string(area.size()) + " areas for " + std::to_string(mesh.vertices.size()) +
                         " vertices");
    double c = 0, b = 0;
    for (std::size_t v = 0; v < area.size(); ++v) c += area[v] * std::sqrt(tensors[v].det());
    for (const auto& [p, q] : boundary)
        b += ((tensors[std::size_t(p)] + tensors[std::size_t(q)]) * 0.5)
                 .norm(mesh.vertices[std::size_t(q)] - mesh.vertices[std::size_t(p)]);
    return 2 * c / std::sqrt(3.0) + b / 2;
}

double metricComplexity(const MetricField& metric) {
    const std::vector<double> a = nodeAreas(metric.geometry());
    double c = 0;
    for (std::size_t i = 0; i < a.size(); ++i) c += a[i] * std::sqrt(metric.node(i).det());
    return c;
}

Tensor2 impliedTensor(const Point2& a, const Point2& b, const Point2& c) {
    Eigen::Matrix3d m;
    const Point2 e[3] = {b - a, c - b, a - c};
    for (int k = 0; k < 3; ++k) m.row(k) << e[k].x() * e[k].x(), 2 * e[k].x() * e[k].y(), e[k].y() * e[k].y();
    const Eigen::Vector3d x = m.fullPivLu().solve(Eigen::Vector3d::Ones());
    const Tensor2 t(x(0), x(1), x(2));
    if (!t.isSPD() || !(std::abs(orient2d(a, b, c)) > 0)) throw InputError("implied metric: a degenerate triangle");
    return t;
}

MeshMetric impliedMetric(const TriMesh& mesh) {
    std::vector<Tensor2> sum(mesh.vertices.size(), Tensor2(0, 0, 0));
    std::vector<double> weight(mesh.vertices.size(), 0);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        const Tensor2 l =
            tensorLog(impliedTensor(mesh.vertices[std::size_t(tri[0])], mesh.vertices[std::size_t(tri[1])],
                                    mesh.vertices[std::size_t(tri[2])]));
        const double w = std::abs(mesh.doubleArea(t));
        for (int v : tri) {
            sum[std::size_t(v)] = sum[std::size_t(v)] + w * l;
            weight[std::size_t(v)] += w;
        }
    }
    const auto lonely = std::find_if(weight.begin(), weight.end(), [](double w) { return !(w > 0); });
    if (lonely != weight.end())
        throw InputError("implied metric: vertex " + std::to_string(lonely - weight.begin()) + " is in no triangle");
    std::vector<Tensor2> m(sum.size());
    for (std::size_t v = 0; v < m.size(); ++v) m[v] = tensorExp(sum[v] * (1 / weight[v]));
    TriMesh plain = mesh;
    plain.attributeCount = 0;
    plain.attributes.clear();
    return MeshMetric(std::move(plain), std::move(m), "implied metric");
}

}  // namespace riemesh::core
