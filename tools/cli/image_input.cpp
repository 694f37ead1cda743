#include "image_input.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/imaging/image_io.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace riemesh::cli {

namespace {

std::uint32_t bigEndian32(const unsigned char* b) {
    return std::uint32_t(b[0]) << 24 | std::uint32_t(b[1]) << 16 | std::uint32_t(b[2]) << 8 | std::uint32_t(b[3]);
}

std::string sizeText(std::uint64_t w, std::uint64_t h) { return std::to_string(w) + " x " + std::to_string(h); }

/// Walks the chunks of a PNG (signature already read) up to IEND.
void checkPng(const std::string& path, std::ifstream& in, std::uint64_t fileSize) {
    std::uint64_t at = 8;
    for (int chunk = 0;; ++chunk) {
        unsigned char head[8];
        if (at + 8 > fileSize || !in.seekg(std::streamoff(at)).read(reinterpret_cast<char*>(head), 8))
            throw core::InputError(path + ": truncated PNG: the file ends at byte " + std::to_string(fileSize) +
                                   ", before its IEND chunk");
        const std::uint64_t length = bigEndian32(head);
        const std::string type(reinterpret_cast<const char*>(head + 4), 4);
        if (at + 12 + length > fileSize)
            throw core::InputError(path + ": truncated PNG: chunk " + type + " at byte " + std::to_string(at) +
                                   " needs " + std::to_string(12 + length) + " bytes, the file ends at byte " +
                                   std::to_string(fileSize));
        if (chunk == 0 && type == "IHDR" && length >= 8) {
            unsigned char size[8];
            in.read(reinterpret_cast<char*>(size), 8);
            const std::uint32_t w = bigEndian32(size), h = bigEndian32(size + 4);
            if (in && (w == 0 || h == 0))
                throw core::InputError(path + ": the PNG header gives " + sizeText(w, h) +
                                       " pixels: an image needs at least one row and one column");
        }
        if (type == "IEND") return;
        at += 12 + length;
    }
}

/// The next header number of a PNM file (whitespace and # comments skipped); -1 if none.
long pnmNumber(std::ifstream& in) {
    int c = in.get();
    while (c != EOF && (std::isspace(c) || c == '#')) {
        if (c == '#')
            while (c != EOF && c != '\n') c = in.get();
        c = in.get();
    }
    if (c == EOF || !std::isdigit(c)) return -1;
    long v = 0;
    for (; c != EOF && std::isdigit(c) && v < 1000000000L; c = in.get()) v = 10 * v + (c - '0');
    return v;
}

/// Checks the size a binary PGM (P5) or PPM (P6) announces against its length.
void checkPnm(const std::string& path, std::ifstream& in, char kind, std::uint64_t fileSize) {
    in.seekg(2);
    const long w = pnmNumber(in), h = pnmNumber(in), maxval = pnmNumber(in);
    if (w < 0 || h < 0 || maxval <= 0) return;  // malformed: the decoder says so
    if (w == 0 || h == 0)
        throw core::InputError(path + ": the P" + std::string(1, kind) + " header gives " + sizeText(w, h) +
                               " pixels: an image needs at least one row and one column");
    const std::uint64_t bytes = std::uint64_t(w) * std::uint64_t(h) * (kind == '6' ? 3 : 1) * (maxval > 255 ? 2 : 1);
    const std::uint64_t data = std::uint64_t(in.tellg());  // one whitespace byte after maxval was consumed
    if (data + bytes > fileSize)
        throw core::InputError(path + ": truncated P" + std::string(1, kind) + ": " + sizeText(w, h) + " pixels need " +
                               std::to_string(bytes) + " bytes after the header, the file has " +
                               std::to_string(fileSize - std::min(fileSize, data)));
}

}  // namespace

void checkImageHeader(const std::string& path) {
    std::error_code ec;
    const std::uint64_t size = std::filesystem::file_size(path, ec);
    std::ifstream in(path, std::ios::binary);
    std::array<unsigned char, 8> sig{};
    if (ec || !in || !in.read(reinterpret_cast<char*>(sig.data()), sig.size())) return;  // the reader reports it
    const std::array<unsigned char, 8> png{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (sig == png) checkPng(path, in, size);
    if (sig[0] == 'P' && (sig[1] == '5' || sig[1] == '6') && std::isspace(sig[2]))
        checkPnm(path, in, char(sig[1]), size);
}

ImageInput readImageInput(const std::string& path, const Context& ctx) {
    Stage s(ctx, "read " + path);
    checkImageHeader(path);
    ImageInput in;
    in.image = imaging::readImage(path);
    imaging::ImageValuesOptions vo;
    vo.what = path;
    in.values = imaging::toImageValues(in.image, vo);
    return in;
}

double vertexBudget(const std::string& path, const imaging::ImageValues& values, double vertices,
                    double densityPercent) {
    const double pixels = double(values.pixelCount());
    const double n = vertices > 0 ? vertices : std::round(densityPercent / 100.0 * pixels);
    if (n < 3 || n > pixels)
        throw core::InputError(path + ": vertex budget " + std::to_string(long(n)) +
                               " must be between 3 and the pixel count " + std::to_string(values.pixelCount()));
    return n;
}

}  // namespace riemesh::cli
