#pragma once
/// \file rmz_raster.hpp (private)
/// Pixel loops over lattice triangles with exact integer barycentric weights, shared by the
/// .rmz decoder's rendering and the encoder's least-squares fit.

#include "rmz_delaunay.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace riemesh::imaging::detail {

/// Calls f(pixelIndex, w0, w1, w2, twiceArea) for every pixel centre in the closed triangle
/// (a, b, c) (counter-clockwise, twiceArea > 0); w_k = twice the area of the sub-triangle
/// opposite corner k, so w0 + w1 + w2 = twiceArea and the PL value is sum w_k v_k / twiceArea.
template <class F>
void forEachPixelIn(LatticePoint a, LatticePoint b, LatticePoint c, int width, F&& f) {
    const std::int64_t area = std::int64_t(b.x - a.x) * (c.y - a.y) - std::int64_t(b.y - a.y) * (c.x - a.x);
    if (area <= 0) return;
    const int x0 = std::min({a.x, b.x, c.x}), x1 = std::max({a.x, b.x, c.x});
    const int y0 = std::min({a.y, b.y, c.y}), y1 = std::max({a.y, b.y, c.y});
    // w0 = orient(b, c, p) = (c.x-b.x)(p.y-b.y) - (c.y-b.y)(p.x-b.x): steps -(c.y-b.y) along x.
    auto edge = [](LatticePoint u, LatticePoint v, int px, int py) {
        return std::int64_t(v.x - u.x) * (py - u.y) - std::int64_t(v.y - u.y) * (px - u.x);
    };
    const std::int64_t d0 = -(c.y - b.y), d1 = -(a.y - c.y), d2 = -(b.y - a.y);
    for (int y = y0; y <= y1; ++y) {
        std::int64_t w0 = edge(b, c, x0, y), w1 = edge(c, a, x0, y), w2 = edge(a, b, x0, y);
        const std::int64_t row = std::int64_t(y) * width;
        for (int x = x0; x <= x1; ++x, w0 += d0, w1 += d1, w2 += d2)
            if (w0 >= 0 && w1 >= 0 && w2 >= 0) f(row + x, w0, w1, w2, area);
    }
}

/// floor(num / den) for den > 0.
inline std::int64_t floorDiv(std::int64_t num, std::int64_t den) {
    const std::int64_t q = num / den;
    return (num % den != 0 && num < 0) ? q - 1 : q;
}

/// The PL value sum w_k v_k / area rounded to the nearest integer (halves upwards).
inline std::int64_t roundedValue(std::int64_t w0, std::int64_t w1, std::int64_t w2, std::int64_t area, std::int64_t v0,
                                 std::int64_t v1, std::int64_t v2) {
    return floorDiv(2 * (w0 * v0 + w1 * v1 + w2 * v2) + area, 2 * area);
}

}  // namespace riemesh::imaging::detail
