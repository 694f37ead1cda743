/// \file pixel_order.cpp
/// PixelMesh::reorder: vertices and triangles renumbered along a Hilbert curve through the pixel
/// rectangle. The improvement's passes walk vertices and triangles by index; after the metric
/// sampling (farthest points, scattered over the image in turn) and the insertion batches (new
/// vertices in order of error) consecutive indices lie anywhere, so on large images every step
/// of a pass fetches the per-pixel arrays, the pixel lists and the moments from cold memory.
/// Along the curve consecutive stars are neighbours and share their rows of pixels.

#include "riemesh/core/internal/hilbert.hpp"
#include "pixel_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace riemesh::imaging::detail {

namespace {

/// The Hilbert index of a point of the pixel rectangle, at a quarter of a pixel (images up to
/// 16384 pixels a side keep distinct cells for points a pixel apart).
std::uint64_t hilbertKey(const core::Point2& p) {
    auto cell = [](double v) { return std::uint32_t(std::clamp(std::floor(4 * v), 0.0, 65535.0)); };
    return core::internal::hilbertIndex(cell(p.x()), cell(p.y()));
}

/// The permutation that sorts `keys` (ties by index): order[new] = old.
std::vector<int> sortedOrder(const std::vector<std::uint64_t>& keys) {
    std::vector<int> order(keys.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
        return keys[std::size_t(a)] != keys[std::size_t(b)] ? keys[std::size_t(a)] < keys[std::size_t(b)] : a < b;
    });
    return order;
}

/// out[new] = in[order[new]], `stride` entries per element.
template <class T>
void permute(std::vector<T>& in, const std::vector<int>& order, std::size_t stride = 1) {
    std::vector<T> out;
    out.reserve(in.size());
    for (int old : order)
        for (std::size_t k = 0; k < stride; ++k) out.push_back(std::move(in[std::size_t(old) * stride + k]));
    in.swap(out);
}

/// The inverse permutation: inverse[old] = new.
std::vector<int> inverseOf(const std::vector<int>& order) {
    std::vector<int> inverse(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) inverse[std::size_t(order[i])] = int(i);
    return inverse;
}

}  // namespace

void PixelMesh::renumber(const std::vector<int>& vOrder, const std::vector<int>& tOrder) {
    ++edits_;
    trial_.v = -1;
    rawBaseV_ = -1;
    lastSplit_ = {-1, -1, -1};
    starStart_.clear(), star_.clear();  // buildStars() again before a relocation
    const std::vector<int> newV = inverseOf(vOrder), newT = inverseOf(tOrder);
    permute(pos_, vOrder);
    permute(values_, vOrder, std::size_t(image_.channels));
    permute(vertexId_, vOrder);
    for (auto& tr : tri_)
        for (int& v : tr) v = newV[std::size_t(v)];
    permute(tri_, tOrder);
    permute(nbr_, tOrder);
    for (auto& nb : nbr_)
        for (int& u : nb)
            if (u >= 0) u = newT[std::size_t(u)];
    permute(err_, tOrder);
    permute(mom_, tOrder);
    permute(pix_, tOrder);
    permute(triangleId_, tOrder);
    for (std::int32_t& t : ownerOf_)
        if (t >= 0) t = newT[std::size_t(t)];
}

void PixelMesh::reorder() {
    if (vertexId_.empty()) {  // the numbering of the constructor's mesh, kept for restoreOrder
        vertexId_.resize(pos_.size()), triangleId_.resize(tri_.size());
        std::iota(vertexId_.begin(), vertexId_.end(), 0);
        std::iota(triangleId_.begin(), triangleId_.end(), 0);
    }
    std::vector<std::uint64_t> keys(pos_.size());
    for (std::size_t v = 0; v < pos_.size(); ++v) keys[v] = hilbertKey(pos_[v]);
    const std::vector<int> vOrder = sortedOrder(keys);
    keys.resize(tri_.size());
    for (std::size_t t = 0; t < tri_.size(); ++t) {
        const auto& tr = tri_[t];
        keys[t] = hilbertKey((pos_[tr[0]] + pos_[tr[1]] + pos_[tr[2]]) / 3.0);
    }
    renumber(vOrder, sortedOrder(keys));
}

void PixelMesh::restoreOrder() {
    if (vertexId_.empty()) return;
    std::vector<int> vOrder(pos_.size()), tOrder(tri_.size());
    for (std::size_t v = 0; v < pos_.size(); ++v) vOrder[std::size_t(vertexId_[v])] = int(v);
    for (std::size_t t = 0; t < tri_.size(); ++t) tOrder[std::size_t(triangleId_[t])] = int(t);
    renumber(vOrder, tOrder);
}

}  // namespace riemesh::imaging::detail
