#include "riemesh/core/internal/hilbert.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

using riemesh::core::internal::hilbertIndex;

// The first 4^k positions of the curve fill the 2^k x 2^k square at the origin, one cell each,
// and consecutive positions are side neighbours (the property the mesh orders rely on).
TEST(Hilbert, FillsTheSquareAtTheOriginWithSideSteps) {
    constexpr int n = 256;
    std::vector<int> cellAt(n * n, -1);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const std::uint64_t d = hilbertIndex(std::uint32_t(x), std::uint32_t(y));
            ASSERT_LT(d, std::uint64_t(n * n)) << x << ", " << y;
            ASSERT_EQ(cellAt[std::size_t(d)], -1) << "position " << d << " twice";
            cellAt[std::size_t(d)] = y * n + x;
        }
    for (int d = 1; d < n * n; ++d) {
        const int a = cellAt[std::size_t(d - 1)], b = cellAt[std::size_t(d)];
        EXPECT_EQ(std::abs(a % n - b % n) + std::abs(a / n - b / n), 1) << "step " << d;
    }
    EXPECT_EQ(hilbertIndex(0, 0), 0u);
    EXPECT_EQ(hilbertIndex(65535, 0), 65536ull * 65536ull - 1);  // the curve ends at the far corner of its side
}
