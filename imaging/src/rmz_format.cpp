/// \file rmz_format.cpp
/// The .rmz container and payload (docs/rmz-format.md): header, lattice occupancy in raster order with causal contexts
/// bits, predicted quantised values, CRC-32; the decoder's triangulation and rendering.

#include "rmz_format.hpp"

#include "rmz_range_coder.hpp"
#include "rmz_raster.hpp"

#include "riemesh/core/error.hpp"

#include <zlib.h>

#include <algorithm>
#include <stdexcept>

namespace riemesh::imaging::detail {

namespace {

constexpr std::uint8_t kMagic[3] = {'R', 'M', 'Z'};
constexpr int kContexts = 6;
constexpr std::int64_t kMaxValue =
    4096;  ///< largest |q * step| a decoder accepts  ///< value contexts: bit length of the neighbours' spread, capped

std::uint32_t crcOf(const std::uint8_t* data, std::size_t size) {
    return std::uint32_t(crc32(crc32(0L, Z_NULL, 0), data, uInt(size)));
}

void putVarint(std::vector<std::uint8_t>& out, std::uint64_t v) {
    while (v >= 0x80) {
        out.push_back(std::uint8_t(v | 0x80));
        v >>= 7;
    }
    out.push_back(std::uint8_t(v));
}

/// Adaptive models of the payload.
struct Models {
    std::array<BitModel, 16> occupancy;  ///< [occupancyContext]
    struct Channel {
        std::array<BitModel, kContexts> zero, sign;
        std::array<GammaModel, kContexts> magnitude;
    };
    std::array<Channel, 2> channel;  ///< grey/luma, chroma
};

/// Occupancy context of lattice node (x, y) from the causal window (rows y-3 .. y-1 at columns
/// x-3 .. x+3, and row y at columns x-3 .. x-1): min(occupied nodes, 3) * 4 + (Chebyshev distance
/// of the nearest occupied one, 4 when there is none) - 1.
int occupancyContext(const std::vector<char>& grid, int width, int x, int y) {
    int count = 0, nearest = 4;
    for (int dy = -3; dy <= 0; ++dy) {
        if (y + dy < 0) continue;
        const char* row = &grid[std::size_t(y + dy) * std::size_t(width)];
        for (int dx = -3; dx <= (dy < 0 ? 3 : -1); ++dx) {
            if (x + dx < 0 || x + dx >= width || !row[x + dx]) continue;
            ++count;
            nearest = std::min(nearest, std::max(dx < 0 ? -dx : dx, -dy));
        }
    }
    return std::min(count, 3) * 4 + nearest - 1;
}

bool isCorner(int x, int y, int width, int height) { return (x == 0 || x == width - 1) && (y == 0 || y == height - 1); }

/// Codes the occupancy of the width x height lattice nodes in raster order (the corners are not
/// coded; the scan stops after the last vertex). `grid` holds the occupancy.
void encodeOccupancy(RangeEncoder& rc, Models& m, const std::vector<char>& grid, int width, int height,
                     std::size_t vertices) {
    std::size_t left = vertices - 4;
    for (int y = 0; y < height && left > 0; ++y)
        for (int x = 0; x < width && left > 0; ++x) {
            if (isCorner(x, y, width, height)) continue;
            const bool full = grid[std::size_t(y) * std::size_t(width) + std::size_t(x)] != 0;
            rc.encode(m.occupancy[std::size_t(occupancyContext(grid, width, x, y))], full);
            left -= std::size_t(full);
        }
}

/// Decodes what encodeOccupancy coded: the occupied nodes, raster order; false when the payload
/// ends the scan before `vertices` nodes are occupied.
bool decodeOccupancy(RangeDecoder& rc, Models& m, int width, int height, std::size_t vertices,
                     std::vector<LatticePoint>& out) {
    std::vector<char> grid(std::size_t(width) * std::size_t(height), 0);
    std::size_t left = vertices - 4;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            char& node = grid[std::size_t(y) * std::size_t(width) + std::size_t(x)];
            if (isCorner(x, y, width, height))
                node = 1;
            else if (left > 0 && rc.decode(m.occupancy[std::size_t(occupancyContext(grid, width, x, y))]) == 1)
                node = 1, --left;
            if (node) out.push_back({x, y});
        }
    return left == 0;
}

int bitLength(std::int64_t v) {
    int n = 0;
    while (v > 0) ++n, v >>= 1;
    return n;
}

/// Prediction and context of value k of vertex i from its decoded (lower-index) neighbours.
std::pair<std::int64_t, int> predict(const RmzContent& c, const RmzMesh& mesh, std::size_t i, int k) {
    std::int64_t sum = 0, lo = 0, hi = 0;
    std::int64_t n = 0;
    for (int j : mesh.neighbours[i]) {
        if (std::size_t(j) >= i) break;
        const std::int64_t q = c.values[std::size_t(j) * std::size_t(c.channels) + std::size_t(k)];
        lo = n == 0 ? q : std::min(lo, q);
        hi = n == 0 ? q : std::max(hi, q);
        sum += q, ++n;
    }
    if (n == 0) return {k == 0 ? (128 + c.steps[0] / 2) / c.steps[0] : 0, kContexts - 1};
    return {floorDiv(2 * sum + n, 2 * n), std::min(bitLength(hi - lo), kContexts - 1)};
}

void failRmz(const std::string& what, const std::string& problem) { throw core::InputError(what + ": " + problem); }

}  // namespace

std::int64_t dequantised(const RmzContent& c, std::size_t vertex, int k) {
    const std::int64_t q = c.values[vertex * std::size_t(c.channels) + std::size_t(k)];
    return (k == 0 ? 0 : 128) + q * c.steps[k == 0 ? 0 : 1];
}

RmzMesh triangulateRmz(const RmzContent& c) {
    LatticeDelaunay dt(c.width, c.height);
    std::vector<int> toContent(c.points.size(), -1);  // Delaunay vertex -> content vertex
    const std::array<LatticePoint, 4> corners = {
        LatticePoint{0, 0}, {c.width - 1, 0}, {c.width - 1, c.height - 1}, {0, c.height - 1}};
    for (std::size_t i = 0; i < c.points.size(); ++i) {
        const LatticePoint p = c.points[i];
        int v = -1;
        for (int k = 0; k < 4; ++k)
            if (p.x == corners[std::size_t(k)].x && p.y == corners[std::size_t(k)].y) v = k;
        if (v < 0) v = dt.insert(p.x, p.y);
        if (std::size_t(v) >= toContent.size()) throw std::invalid_argument("rmz: duplicate vertex");
        toContent[std::size_t(v)] = int(i);
    }
    if (std::find(toContent.begin(), toContent.end(), -1) != toContent.end())
        throw std::invalid_argument("rmz: a corner of the image is not a vertex");
    RmzMesh mesh;
    for (const auto& t : dt.triangles())
        mesh.triangles.push_back(
            {toContent[std::size_t(t[0])], toContent[std::size_t(t[1])], toContent[std::size_t(t[2])]});
    const auto adj = dt.adjacency();
    mesh.neighbours.resize(c.points.size());
    for (std::size_t v = 0; v < adj.size(); ++v) {
        auto& n = mesh.neighbours[std::size_t(toContent[v])];
        for (int u : adj[v]) n.push_back(toContent[std::size_t(u)]);
        std::sort(n.begin(), n.end());
    }
    return mesh;
}

std::vector<std::uint8_t> writeRmz(const RmzContent& c, const RmzMesh& mesh) {
    if (c.channels != 1 && c.channels != 3) throw std::invalid_argument("rmz: channels must be 1 or 3");
    if (c.values.size() != c.points.size() * std::size_t(c.channels)) throw std::invalid_argument("rmz: value count");
    for (int s : c.steps)
        if (s < 1 || s > 255) throw std::invalid_argument("rmz: value step out of [1, 255]");
    std::vector<std::uint8_t> out(kMagic, kMagic + 3);
    out.push_back(std::uint8_t(kRmzVersion));
    putVarint(out, std::uint64_t(c.width));
    putVarint(out, std::uint64_t(c.height));
    out.push_back(std::uint8_t(c.channels));
    putVarint(out, c.points.size());
    out.push_back(std::uint8_t(c.steps[0]));
    if (c.channels == 3) out.push_back(std::uint8_t(c.steps[1]));
    if (c.spacing < 1 || c.spacing > 64) throw std::invalid_argument("rmz: lattice spacing out of [1, 64]");
    out.push_back(std::uint8_t(c.spacing));

    RangeEncoder rc;
    auto models = std::make_unique<Models>();
    const int g = c.spacing, cw = latticeNodes(c.width, g), chh = latticeNodes(c.height, g);
    std::vector<char> grid(std::size_t(cw) * std::size_t(chh), 0);
    for (const LatticePoint& p : c.points) {
        const LatticePoint q{p.x == c.width - 1 ? cw - 1 : p.x / g, p.y == c.height - 1 ? chh - 1 : p.y / g};
        if (latticeCoordinate(q.x, c.width, g) != p.x || latticeCoordinate(q.y, c.height, g) != p.y)
            throw std::invalid_argument("rmz: vertex off the lattice of the spacing");
        grid[std::size_t(q.y) * std::size_t(cw) + std::size_t(q.x)] = 1;
    }
    if (c.points.size() < 4 || !grid[0] || !grid[std::size_t(cw) - 1] || !grid[grid.size() - std::size_t(cw)] ||
        !grid.back())
        throw std::invalid_argument("rmz: a corner of the image is not a vertex");
    encodeOccupancy(rc, *models, grid, cw, chh, c.points.size());
    for (std::size_t i = 0; i < c.points.size(); ++i)
        for (int k = 0; k < c.channels; ++k) {
            const auto [pred, ctx] = predict(c, mesh, i, k);
            const std::int64_t r = c.values[i * std::size_t(c.channels) + std::size_t(k)] - pred;
            auto& m = models->channel[k == 0 ? 0 : 1];
            rc.encode(m.zero[std::size_t(ctx)], r == 0);
            if (r == 0) continue;
            rc.encode(m.sign[std::size_t(ctx)], r < 0);
            const std::int64_t mag = r < 0 ? -r : r;
            if (mag >= (1 << GammaModel::kMaxBits)) throw std::invalid_argument("rmz: value residual too large");
            encodeGamma(rc, m.magnitude[std::size_t(ctx)], std::uint32_t(mag));
        }
    const std::vector<std::uint8_t> payload = rc.finish();
    out.insert(out.end(), payload.begin(), payload.end());
    const std::uint32_t crc = crcOf(out.data(), out.size());
    for (int b = 0; b < 4; ++b) out.push_back(std::uint8_t(crc >> (8 * b)));
    return out;
}

RmzContent readRmz(const std::uint8_t* data, std::size_t size, const std::string& what, std::size_t maxPixels,
                   RmzMesh& mesh) {
    if (size < 3 || !std::equal(kMagic, kMagic + 3, data)) failRmz(what, "not an .rmz file (no RMZ signature)");
    if (size < 14) failRmz(what, "truncated .rmz file (" + std::to_string(size) + " bytes)");
    if (data[3] != kRmzVersion)
        failRmz(what, "format version " + std::to_string(data[3]) + "; this decoder reads version " +
                          std::to_string(kRmzVersion));
    std::uint32_t stored = 0;
    for (int b = 0; b < 4; ++b) stored |= std::uint32_t(data[size - 4 + std::size_t(b)]) << (8 * b);
    if (stored != crcOf(data, size - 4)) failRmz(what, "checksum mismatch: the file is damaged or truncated");
    const std::size_t end = size - 4;
    std::size_t pos = 4;
    auto varint = [&](const char* field) {
        std::uint64_t v = 0;
        for (int shift = 0;; shift += 7) {
            if (pos >= end || shift > 35) failRmz(what, std::string("bad header field ") + field);
            const std::uint8_t b = data[pos++];
            v |= std::uint64_t(b & 0x7F) << shift;
            if (!(b & 0x80)) return v;
        }
    };
    auto byte = [&](const char* field) {
        if (pos >= end) failRmz(what, std::string("header ends before ") + field);
        return int(data[pos++]);
    };
    RmzContent c;
    const std::uint64_t w = varint("width"), h = varint("height");
    const std::string dims = std::to_string(w) + " x " + std::to_string(h);
    if (w < 2 || h < 2) failRmz(what, "declared image size " + dims + " is below 2 x 2 pixels");
    if (w > 32768 || h > 32768 || w * h > maxPixels)
        failRmz(what, "declared image size " + dims + " exceeds the decoder's limit (32768 pixels a side, " +
                          std::to_string(maxPixels) + " pixels)");
    c.width = int(w), c.height = int(h);
    c.channels = byte("channels");
    if (c.channels != 1 && c.channels != 3)
        failRmz(what, "declared channel count " + std::to_string(c.channels) + " (1 or 3 expected)");
    const std::uint64_t n = varint("vertex count");
    if (n < 4 || n > w * h)
        failRmz(what, "declared vertex count " + std::to_string(n) + " outside [4, " + std::to_string(w * h) + "]");
    c.steps[0] = byte("value step");
    c.steps[1] = c.channels == 3 ? byte("chroma step") : c.steps[0];
    if (c.steps[0] == 0 || c.steps[1] == 0) failRmz(what, "value step 0");
    c.spacing = byte("lattice spacing");
    if (c.spacing < 1 || c.spacing > 64)
        failRmz(what, "declared lattice spacing " + std::to_string(c.spacing) + " outside [1, 64]");
    const int cw = latticeNodes(c.width, c.spacing), chh = latticeNodes(c.height, c.spacing);
    if (n > std::uint64_t(cw) * std::uint64_t(chh))
        failRmz(what, "declared vertex count " + std::to_string(n) + " exceeds the " + std::to_string(cw * chh) +
                          " lattice nodes");

    RangeDecoder rc(data + pos, end - pos);
    auto models = std::make_unique<Models>();
    c.points.reserve(std::size_t(n));
    if (!decodeOccupancy(rc, *models, cw, chh, std::size_t(n), c.points))
        failRmz(what,
                "corrupt payload: the lattice occupancy does not hold the declared " + std::to_string(n) + " vertices");
    for (LatticePoint& p : c.points)
        p = {latticeCoordinate(p.x, c.width, c.spacing), latticeCoordinate(p.y, c.height, c.spacing)};
    std::sort(c.points.begin(), c.points.end(),
              [](LatticePoint a, LatticePoint b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
    try {
        mesh = triangulateRmz(c);
    } catch (const std::invalid_argument&) {
        failRmz(what, "corrupt payload: the four image corners are not all vertices");
    }
    c.values.assign(c.points.size() * std::size_t(c.channels), 0);
    for (std::size_t i = 0; i < c.points.size(); ++i)
        for (int k = 0; k < c.channels; ++k) {
            const auto [pred, ctx] = predict(c, mesh, i, k);
            auto& m = models->channel[k == 0 ? 0 : 1];
            std::int64_t q = pred;
            if (rc.decode(m.zero[std::size_t(ctx)]) == 0) {
                const bool negative = rc.decode(m.sign[std::size_t(ctx)]) == 1;
                const std::uint32_t mag = decodeGamma(rc, m.magnitude[std::size_t(ctx)]);
                if (mag == 0) failRmz(what, "corrupt payload: bad value code at vertex " + std::to_string(i));
                q += negative ? -std::int64_t(mag) : std::int64_t(mag);
            }
            if (q * c.steps[k == 0 ? 0 : 1] < -kMaxValue || q * c.steps[k == 0 ? 0 : 1] > kMaxValue)
                failRmz(what, "corrupt payload: value out of range at vertex " + std::to_string(i));
            c.values[i * std::size_t(c.channels) + std::size_t(k)] = std::int32_t(q);
        }
    return c;
}

std::array<std::uint8_t, 3> ycbcrToBgr(std::int64_t y, std::int64_t cb, std::int64_t cr) {
    cb -= 128, cr -= 128;
    auto clamp8 = [](std::int64_t v) { return std::uint8_t(std::clamp<std::int64_t>(v, 0, 255)); };
    const std::int64_t r = y + ((91881 * cr + 32768) >> 16);
    const std::int64_t g = y + ((-22554 * cb - 46802 * cr + 32768) >> 16);
    const std::int64_t b = y + ((116130 * cb + 32768) >> 16);
    return {clamp8(b), clamp8(g), clamp8(r)};
}

cv::Mat renderRmz(const RmzContent& c, const RmzMesh& mesh) {
    const int ch = c.channels;
    std::vector<std::int64_t> v(c.points.size() * std::size_t(ch));
    for (std::size_t i = 0; i < c.points.size(); ++i)
        for (int k = 0; k < ch; ++k) v[i * std::size_t(ch) + std::size_t(k)] = dequantised(c, i, k);
    cv::Mat out(c.height, c.width, ch == 1 ? CV_8UC1 : CV_8UC3);
    std::uint8_t* px = out.data;
    for (const auto& t : mesh.triangles) {
        const std::int64_t* va = &v[std::size_t(t[0]) * std::size_t(ch)];
        const std::int64_t* vb = &v[std::size_t(t[1]) * std::size_t(ch)];
        const std::int64_t* vc = &v[std::size_t(t[2]) * std::size_t(ch)];
        forEachPixelIn(c.points[std::size_t(t[0])], c.points[std::size_t(t[1])], c.points[std::size_t(t[2])], c.width,
                       [&](std::int64_t p, std::int64_t w0, std::int64_t w1, std::int64_t w2, std::int64_t area) {
                           if (ch == 1) {
                               px[p] = std::uint8_t(std::clamp<std::int64_t>(
                                   roundedValue(w0, w1, w2, area, va[0], vb[0], vc[0]), 0, 255));
                               return;
                           }
                           const auto bgr = ycbcrToBgr(roundedValue(w0, w1, w2, area, va[0], vb[0], vc[0]),
                                                       roundedValue(w0, w1, w2, area, va[1], vb[1], vc[1]),
                                                       roundedValue(w0, w1, w2, area, va[2], vb[2], vc[2]));
                           std::copy(bgr.begin(), bgr.end(), px + 3 * p);
                       });
    }
    return out;
}

}  // namespace riemesh::imaging::detail
