/// \file mesh_renumber.cpp
/// HalfEdgeMesh::renumberSpatially: vertex and triangle slots in the order of a Hilbert curve,
/// so that the optimisation sweeps (which visit slots in order) walk the mesh through space.

#include "riemesh/refine/mesh_topology.hpp"

#include "riemesh/core/internal/hilbert.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace riemesh::refine {

namespace {

constexpr int kHilbertBits = 16;  ///< lattice of 2^16 x 2^16 cells over the bounding box

/// Lattice coordinate of c in [lo, lo + span] (span > 0), clamped to the lattice.
std::uint32_t cell(double c, double lo, double span) {
    constexpr double top = double((1u << kHilbertBits) - 1);
    return std::uint32_t(std::clamp(std::floor((c - lo) / span * top), 0.0, top));
}

}  // namespace

std::vector<int> HalfEdgeMesh::renumberSpatially() {
    const std::size_t nv = pos_.size(), nt = tri_.size();
    // Vertices: sorted by Hilbert index of their cell in the (square) bounding box, ties by slot.
    Point2 lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
    for (std::size_t v = 0; v < nv; ++v)
        if (vertexAlive(int(v))) lo = lo.cwiseMin(pos_[v]), hi = hi.cwiseMax(pos_[v]);
    const double span = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-300});
    std::vector<std::pair<std::uint64_t, int>> order;
    order.reserve(nv);
    for (std::size_t v = 0; v < nv; ++v)
        if (vertexAlive(int(v)))
            order.push_back(
                {core::internal::hilbertIndex(cell(pos_[v].x(), lo.x(), span), cell(pos_[v].y(), lo.y(), span)),
                 int(v)});
    std::sort(order.begin(), order.end());
    std::vector<int> newV(nv, -1);
    for (std::size_t i = 0; i < order.size(); ++i) newV[std::size_t(order[i].second)] = int(i);
    // Triangles: by their first corner in the new vertex order (a stable counting sort).
    std::vector<int> start(order.size() + 1, 0), newT(nt, -1);
    const auto firstCorner = [&](const std::array<int, 3>& t) {
        return std::min({newV[std::size_t(t[0])], newV[std::size_t(t[1])], newV[std::size_t(t[2])]});
    };
    for (std::size_t t = 0; t < nt; ++t)
        if (triangleAlive(int(t))) ++start[std::size_t(firstCorner(tri_[t])) + 1];
    for (std::size_t i = 0; i + 1 < start.size(); ++i) start[i + 1] += start[i];
    for (std::size_t t = 0; t < nt; ++t)
        if (triangleAlive(int(t))) newT[t] = start[std::size_t(firstCorner(tri_[t]))]++;
    const auto newH = [&](int h) { return h < 0 ? -1 : 3 * newT[std::size_t(h / 3)] + h % 3; };
    const std::size_t liveT = liveTriangles();
    std::vector<std::array<int, 3>> tri(liveT);
    std::vector<int> twin(3 * liveT);
    std::vector<CachedLength> lengths(lengthCache_.empty() ? 0 : 3 * liveT);
    for (std::size_t t = 0; t < nt; ++t) {
        if (newT[t] < 0) continue;
        for (int k = 0; k < 3; ++k) {
            const int h = 3 * int(t) + k, g = twin_[std::size_t(h)], h1 = newH(h), g1 = newH(g);
            tri[std::size_t(newT[t])][std::size_t(k)] = newV[std::size_t(tri_[t][std::size_t(k)])];
            twin[std::size_t(h1)] = g1;
            // A cached length moves to the edge's new key half-edge, its ends in the new order.
            if (!(g < 0 || h < g) || std::size_t(h) >= lengthCache_.size()) continue;
            CachedLength c = lengthCache_[std::size_t(h)];
            if ((origin(h) < target(h)) != (newV[std::size_t(origin(h))] < newV[std::size_t(target(h))]))
                std::swap(c.a, c.b);
            lengths[std::size_t(g1 < 0 ? h1 : std::min(h1, g1))] = c;
        }
    }
    // Per-vertex data in the new order.
    std::vector<Point2> pos(order.size());
    std::vector<int> out(order.size()), markers(vertexMarkers_.empty() ? 0 : order.size());
    std::vector<VertexKind> kinds(order.size());
    std::vector<double> attributes(order.size() * std::size_t(attributeCount_));
    std::vector<CachedTensor> tensors(metricCache_.empty() ? 0 : order.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
        const std::size_t v = std::size_t(order[i].second);
        pos[i] = pos_[v];
        out[i] = newH(out_[v]);
        kinds[i] = kind_[v];
        if (!markers.empty()) markers[i] = vertexMarkers_[v];
        for (std::size_t k = 0; k < std::size_t(attributeCount_); ++k)
            attributes[i * std::size_t(attributeCount_) + k] = attributes_[v * std::size_t(attributeCount_) + k];
        if (!tensors.empty() && v < metricCache_.size()) tensors[i] = metricCache_[v];
    }
    // Constraints re-keyed; the curve parameters follow the ends' new order.
    std::unordered_map<std::uint64_t, ConstraintInfo> constraints;
    constraints.reserve(constraints_.size());
    for (auto [k, c] : constraints_) {
        const int a = newV[std::size_t(k >> 32)], b = newV[std::size_t(k & 0xffffffffu)];
        if (a < 0 || b < 0) continue;  // an edge of a removed vertex: no longer in the mesh
        if (a > b) std::swap(c.sLow, c.sHigh);
        constraints.emplace(key(a, b), c);
    }
    pos_ = std::move(pos);
    out_ = std::move(out);
    kind_ = std::move(kinds);
    vertexMarkers_ = std::move(markers);
    attributes_ = std::move(attributes);
    metricCache_ = std::move(tensors);
    tri_ = std::move(tri);
    twin_ = std::move(twin);
    lengthCache_ = std::move(lengths);
    constraints_ = std::move(constraints);
    freeTris_.clear();
    return newV;
}

}  // namespace riemesh::refine
