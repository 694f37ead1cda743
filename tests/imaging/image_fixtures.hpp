#pragma once
/// \file image_fixtures.hpp
/// Synthetic images for the imaging tests.

#include "riemesh/imaging/image_values.hpp"

#include <cstddef>

namespace riemesh::test {

/// A w x h image with ch channels whose value at (row, col, channel) is f(row, col, channel).
inline imaging::ImageValues makeImage(int w, int h, int ch, auto f) {
    imaging::ImageValues v;
    v.width = w, v.height = h, v.channels = ch;
    v.data.resize(std::size_t(w) * h * ch);
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c)
            for (int k = 0; k < ch; ++k) v.at(r, c, k) = float(f(r, c, k));
    return v;
}

}  // namespace riemesh::test
