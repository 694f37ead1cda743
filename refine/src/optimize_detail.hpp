#pragma once
/// \file optimize_detail.hpp
/// Private helpers of the optimisation steps: the metric at a point (nullptr = Euclidean),
/// orientation tests, edge loops, and running a HalfEdgeMesh step on a TriMesh in place.

#include "riemesh/core/internal/predicates.hpp"
#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/core/metric_field.hpp"
#include "riemesh/refine/mesh_topology.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace riemesh::refine::detail {

using core::Point2;
using core::Tensor2;

/// The metric at p, the identity when there is no metric.
inline Tensor2 metricAt(const core::MetricField* m, const Point2& p) { return m ? m->at(p) : Tensor2::identity(); }

/// The metric at vertex v: looked up once per position and cached in the mesh
/// (HalfEdgeMesh::vertexMetric); the identity when there is no metric.
inline Tensor2 vertexTensor(const HalfEdgeMesh& mesh, const core::MetricField* m, int v) {
    return m ? mesh.vertexMetric(v, *m) : Tensor2::identity();
}

/// The metric of a triangle from its corners' tensors: their mean, i.e. the metric interpolated
/// linearly over the triangle and taken at its centroid (the convention of metrics given per
/// vertex, as BAMG and MMG use them).
inline Tensor2 meanTensor(const Tensor2& a, const Tensor2& b, const Tensor2& c) { return (a + b + c) * (1.0 / 3.0); }

/// The metric of triangle (a, b, c) of the mesh, from the cached vertex tensors.
inline Tensor2 triangleTensor(const HalfEdgeMesh& mesh, const core::MetricField* m, int a, int b, int c) {
    if (!m) return Tensor2::identity();
    return meanTensor(mesh.vertexMetric(a, *m), mesh.vertexMetric(b, *m), mesh.vertexMetric(c, *m));
}

/// The metric of live triangle t of the mesh (see triangleTensor).
inline Tensor2 triangleTensor(const HalfEdgeMesh& mesh, const core::MetricField* m, int t) {
    const auto& x = mesh.triangle(t);
    return triangleTensor(mesh, m, x[0], x[1], x[2]);
}

/// Metric length of segment pq (integrated over `samples` pieces; Euclidean without a metric).
inline double metricLength(const core::MetricField* m, const Point2& p, const Point2& q, int samples) {
    return m ? core::integratedLength(*m, p, q, samples) : (q - p).norm();
}

/// The point of segment pq halfway along its metric length (the metric piecewise constant over
/// `samples` pieces, as metricLength integrates it); the Euclidean midpoint without a metric.
inline Point2 metricMidpoint(const core::MetricField* m, const Point2& p, const Point2& q, int samples) {
    if (!m || samples < 1) return 0.5 * (p + q);
    const Point2 step = (q - p) / samples;
    std::vector<double> piece(static_cast<std::size_t>(samples));
    double total = 0;
    for (int k = 0; k < samples; ++k) total += piece[std::size_t(k)] = m->at(p + (k + 0.5) * step).norm(step);
    double walked = 0;
    for (int k = 0; k < samples; ++k) {
        const double l = piece[std::size_t(k)];
        if (walked + l >= 0.5 * total && l > 0) return p + (k + (0.5 * total - walked) / l) * step;
        walked += l;
    }
    return 0.5 * (p + q);
}

/// Quality 4 sqrt(3) |T|_M / sum |e|^2_M of abc under m (<= 0 when abc is not counter-clockwise).
inline double metricQuality(const Point2& a, const Point2& b, const Point2& c, const Tensor2& m) {
    const double sum = m.quad(b - a) + m.quad(c - b) + m.quad(a - c);
    const double area = 0.5 * core::orient2d(a, b, c) * std::sqrt(std::max(m.det(), 0.0));
    return sum > 0 ? 4 * std::sqrt(3.0) * area / sum : 0;
}

/// Strictly positive orientation, beyond the shared predicate tolerance.
inline bool positiveTriangle(const Point2& a, const Point2& b, const Point2& c) {
    return core::internal::orientation(a, b, c).sign() == core::internal::Sign::Positive;
}

/// Calls f(h) once for every interior, unconstrained edge (h the half-edge with the smaller
/// index); f may flip the edge (later edges are still visited by slot).
template <class F>
void forEachFlippable(const HalfEdgeMesh& m, F&& f) {
    for (int h = 0; h < 3 * m.triangleSlots(); ++h) {
        if (!m.triangleAlive(h / 3)) continue;
        const int g = m.twin(h);
        if (g > h && !m.isConstrained(h)) f(h);
    }
}

/// Edges of the triangles around a set of vertices, each once: the worklist of a local pass.
/// After an edit that moved or re-linked those vertices, these are the only edges whose quad
/// (both triangles) changed, so the only ones a criterion of the quad can judge differently.
class EdgesNear {
public:
    /// The interior, unconstrained edges of the triangles around `vertices` (dead vertices
    /// skipped), as the half-edge h with twin(h) > h.
    const std::vector<int>& collect(const HalfEdgeMesh& m, const std::vector<int>& vertices) {
        out_.clear();
        stamp_.resize(std::size_t(3 * m.triangleSlots()), 0);
        if (++mark_ == 0) std::fill(stamp_.begin(), stamp_.end(), 0), mark_ = 1;
        for (int v : vertices) {
            if (!m.vertexAlive(v)) continue;
            m.forEachOutgoing(v, [&](int h) {
                const int t = h / 3;
                for (int e = 3 * t; e < 3 * t + 3; ++e) {
                    const int g = m.twin(e);
                    if (g < 0) continue;
                    const int k = std::min(e, g);
                    if (stamp_[std::size_t(k)] == mark_) continue;
                    stamp_[std::size_t(k)] = mark_;
                    if (!m.isConstrained(k)) out_.push_back(k);
                }
            });
        }
        return out_;
    }
    /// True when half-edge h (from collect()) is still an interior, unconstrained edge with
    /// twin(h) > h (earlier edits of the pass may have changed it).
    static bool stillFlippable(const HalfEdgeMesh& m, int h) {
        return m.triangleAlive(h / 3) && m.twin(h) > h && !m.isConstrained(h);
    }

private:
    std::vector<unsigned> stamp_;
    unsigned mark_ = 0;
    std::vector<int> out_;
};

/// Builds a HalfEdgeMesh of `mesh` (validating it), runs step on it and writes the result back;
/// the step's result receives, per input vertex, its index in the written-back mesh
/// (result.vertexMap, -1 when removed: collapses, or unreferenced input vertices).
template <class F>
auto editInPlace(core::TriMesh& mesh, const TopologyOptions& topology, F&& step) {
    const std::size_t inputVertices = mesh.vertices.size();
    HalfEdgeMesh he(mesh, topology);
    auto result = step(he);
    mesh = he.toTriMesh(result.vertexMap);
    result.vertexMap.resize(inputVertices);
    return result;
}

}  // namespace riemesh::refine::detail
