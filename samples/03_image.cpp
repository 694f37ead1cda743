// Sample 03: triangulate an image (samples/camera.png, or argv[1]) with an anisotropic Hessian
// metric and a vertex budget, and report PSNR / SSIM.
// Writes 03_image.png (the piecewise-linear rendering) and 03_image.svg (the mesh).
#include "riemesh/core/svg.hpp"
#include "riemesh/imaging/image_approximation.hpp"
#include "riemesh/imaging/image_io.hpp"
#include "riemesh/imaging/image_values.hpp"

#include <cstdio>
#include <exception>
#include <string>

using namespace riemesh;

int main(int argc, char** argv) try {
    const std::string path = argc > 1 ? argv[1] : RIEMESH_SAMPLES_DIR "/camera.png";
    const imaging::ImageValues image = imaging::toImageValues(imaging::readImage(path));

    imaging::ImageApproximationOptions opt;
    opt.vertices = 2000;                                  // vertex budget
    opt.metric.kind = imaging::ImageMetricKind::Hessian;  // anisotropic, L2-optimal shapes
    const imaging::ImageApproximationResult r = imaging::approximateImage(image, opt);

    std::printf("%s: %zu vertices, %zu triangles, PSNR %.2f dB, SSIM %.3f (%.2f s)\n", path.c_str(),
                r.mesh.vertexCount(), r.mesh.triangleCount(), r.psnr, r.ssim, r.timings.total());
    imaging::writeImage("03_image.png", r.rendering);
    core::SvgOptions svg;
    svg.yUp = false;  // image rows point down
    core::writeSvg("03_image.svg", r.mesh, svg);
    std::printf("wrote 03_image.png, 03_image.svg\n");
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "03_image: %s\n", e.what());
    return 1;
}
