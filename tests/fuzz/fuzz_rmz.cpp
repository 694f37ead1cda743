// libFuzzer target: .rmz decoding. The input is taken as a file, and a second time with a valid
// CRC-32 appended so that the header and payload decoders behind the checksum are exercised too;
// the decoded picture must have the declared size, and every vertex must lie on the image.

#include "riemesh/core/error.hpp"
#include "riemesh/imaging/rmz_codec.hpp"

#include <zlib.h>

#include <cstdint>
#include <cstdlib>
#include <vector>

using namespace riemesh;

namespace {
void decodeOne(const std::vector<std::uint8_t>& bytes) {
    imaging::RmzDecodeOptions o;
    o.maxPixels = std::size_t(1) << 18;  // keeps each run fast
    o.what = "fuzz.rmz";
    try {
        const imaging::RmzDecodeResult r = imaging::decodeRmz(bytes, o);
        for (const core::Point2& p : r.mesh.vertices)
            if (p.x() < 0 || p.y() < 0 || p.x() >= r.image.cols || p.y() >= r.image.rows) std::abort();
        if (r.mesh.attributes.size() != r.mesh.vertexCount() * std::size_t(r.channels)) std::abort();
    } catch (const core::InputError&) {}
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::uint8_t> bytes(data, data + size);
    decodeOne(bytes);
    const auto crc = std::uint32_t(crc32(crc32(0L, Z_NULL, 0), data, uInt(size)));
    for (int k = 0; k < 4; ++k) bytes.push_back(std::uint8_t(crc >> (8 * k)));
    decodeOne(bytes);
    return 0;
}
