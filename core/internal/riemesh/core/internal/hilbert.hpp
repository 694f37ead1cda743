#pragma once
/// \file hilbert.hpp
/// Internal (target riemesh::core_internal, not installed).
/// Positions along a Hilbert curve: sorting points by it puts points close in the plane close in
/// the order (memory locality of passes over a mesh, short walks of incremental insertion).

#include <cstdint>
#include <utility>

namespace riemesh::core::internal {

/// Distance along the Hilbert curve of order 16 (through the 65536 x 65536 lattice) of the
/// lattice point (x, y), x and y below 65536.
inline std::uint64_t hilbertIndex(std::uint32_t x, std::uint32_t y) {
    std::uint64_t d = 0;
    for (std::uint32_t s = 1u << 15; s > 0; s >>= 1) {
        const std::uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
        d += std::uint64_t(s) * std::uint64_t(s) * ((3 * rx) ^ ry);
        if (ry == 0) {  // the quadrant rotated into the curve's orientation
            if (rx == 1) x = s - 1 - (x & (s - 1)), y = s - 1 - (y & (s - 1));
            std::swap(x, y);
        }
        x &= s - 1, y &= s - 1;
    }
    return d;
}

}  // namespace riemesh::core::internal
