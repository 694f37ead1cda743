#include "riemesh/imaging/render.hpp"

#include "parallel.hpp"

#include "riemesh/core/error.hpp"

#include <algorithm>
#include <cmath>

namespace riemesh::imaging {

namespace {

void checkValues(const core::TriMesh& mesh, const std::vector<double>& values, int channels) {
    if (channels < 1 || channels > 4 || values.size() != mesh.vertices.size() * std::size_t(channels))
        throw core::InputError("renderPiecewiseLinear: " + std::to_string(values.size()) + " values for " +
                               std::to_string(mesh.vertices.size()) + " vertices and " + std::to_string(channels) +
                               " channels");
}

}  // namespace

ImageValues renderPiecewiseLinear(const core::TriMesh& mesh, const PixelMap& map, const std::vector<double>& values,
                                  int channels, float background) {
    checkValues(mesh, values, channels);
    ImageValues out;
    out.width = map.width;
    out.height = map.height;
    out.channels = channels;
    out.data.assign(out.pixelCount() * std::size_t(channels), background);
    const std::size_t ch = std::size_t(channels);
    forEachPlValue(mesh, map, values, ch, [&](std::size_t p, const double* f) {
        for (std::size_t k = 0; k < ch; ++k) out.data[p * ch + k] = float(f[k]);
    });
    return out;
}

cv::Mat renderPiecewiseLinear8(const core::TriMesh& mesh, const PixelMap& map, const std::vector<double>& values,
                               int channels, int threads) {
    checkValues(mesh, values, channels);
    cv::Mat out = cv::Mat::zeros(map.height, map.width, CV_8UC(channels));
    const std::size_t ch = std::size_t(channels);
    unsigned char* px = out.ptr<unsigned char>(0);  // continuous: freshly allocated
    detail::parallelChunks(map.triangle.size(), 1 << 16, threads, [&](std::size_t, std::size_t b, std::size_t e) {
        forEachPlValueIn(mesh, map, values, ch, b, e, [&](std::size_t p, const double* f) {
            for (std::size_t k = 0; k < ch; ++k)
                px[p * ch + k] = static_cast<unsigned char>(std::clamp(std::round(float(f[k])), 0.0f, 255.0f));
        });
    });
    return out;
}

cv::Mat renderMesh(const core::TriMesh& mesh, int width, int height) {
    if (mesh.attributeCount != 1 && mesh.attributeCount != 3)
        throw core::InputError("renderMesh: the mesh needs 1 or 3 attributes per vertex (grey or BGR), it has " +
                               std::to_string(mesh.attributeCount));
    const PixelMap map = rasterizeMesh(mesh, width, height);
    return renderPiecewiseLinear8(mesh, map, mesh.attributes, mesh.attributeCount);
}

std::vector<std::string> flatTriangleColours(const core::TriMesh& mesh, const std::vector<double>& values,
                                             int channels) {
    if (channels != 1 && channels != 3) throw core::InputError("flatTriangleColours: 1 or 3 channels expected");
    std::vector<std::string> out;
    out.reserve(mesh.triangles.size());
    const std::size_t ch = std::size_t(channels);
    auto byte = [](double x) { return int(std::clamp(std::round(x), 0.0, 255.0)); };
    for (const auto& tri : mesh.triangles) {
        double mean[3] = {0, 0, 0};
        for (std::size_t k = 0; k < ch; ++k)
            mean[k] = (values[std::size_t(tri[0]) * ch + k] + values[std::size_t(tri[1]) * ch + k] +
                       values[std::size_t(tri[2]) * ch + k]) /
                      3.0;
        const int b = byte(mean[0]), g = byte(channels == 3 ? mean[1] : mean[0]),
                  r = byte(channels == 3 ? mean[2] : mean[0]);
        // "#rrggbb" without a format string (the bytes of "#%02x%02x%02x")
        static constexpr char kHex[] = "0123456789abcdef";
        std::string& c = out.emplace_back(7, '#');
        const int bytes[3] = {r, g, b};
        for (std::size_t j = 0; j < 3; ++j) c[1 + 2 * j] = kHex[bytes[j] >> 4], c[2 + 2 * j] = kHex[bytes[j] & 15];
    }
    return out;
}

}  // namespace riemesh::imaging
