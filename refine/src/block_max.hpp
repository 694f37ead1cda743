#pragma once
/// \file block_max.hpp
/// Private: the farthest-node structure of farthest point sampling.
///
/// The grid is cut into B x B blocks; each block keeps (value, node) of its largest value
/// among the nodes inside the domain, and a max segment tree sits over the blocks. Values
/// only ever decrease, so a stored maximum is an upper bound of the block's true maximum;
/// top() rescans the block of a stale top entry (its node's value changed) until the top is
/// current, which makes it the exact global maximum (ties: smallest node index).

#include "riemesh/core/grid.hpp"
#include "riemesh/fastmarch/stencil.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace riemesh::refine::detail {

class BlockMax {
public:
    struct Entry {
        double value = -std::numeric_limits<double>::infinity();  ///< -inf: block has no inside node
        std::uint32_t node = 0;
    };

    /// Builds the structure over `values` (nodes with inside(x) false are ignored).
    void build(const core::Grid2<double>& values, const fastmarch::StencilField& inside, int blockNodes);
    /// The current maximum (rescanning stale blocks as needed); value -inf when no node is inside.
    Entry top(const core::Grid2<double>& values);
    /// Blocks rescanned so far (build not included).
    std::size_t rescans() const { return rescans_; }
    std::size_t memoryBytes() const { return tree_.capacity() * sizeof(Entry); }

private:
    Entry scan(const core::Grid2<double>& values, std::size_t block) const;
    void set(std::size_t block, Entry e);
    static bool better(const Entry& a, const Entry& b) {
        return a.value > b.value || (a.value == b.value && a.node < b.node);
    }

    const fastmarch::StencilField* inside_ = nullptr;
    int b_ = 16, bx_ = 0, by_ = 0;
    std::size_t leaves_ = 1;
    std::vector<Entry> tree_;  ///< 1-based heap layout, leaves at [leaves_, leaves_ + blocks)
    std::size_t rescans_ = 0;
};

}  // namespace riemesh::refine::detail
