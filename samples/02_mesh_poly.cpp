// Sample 02: mesh a .poly domain (samples/key.poly, or argv[1]) by anisotropic Delaunay
// refinement on a fast-marching canvas, with a minimum-angle bound, and report its quality.
// Writes 02_mesh_poly.svg (drawing) and 02_mesh_poly.node / .ele (the mesh).
#include "riemesh/core/domain.hpp"
#include "riemesh/core/mesh_io.hpp"
#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/core/svg.hpp"
#include "riemesh/refine/delaunay_refinement.hpp"
#include "riemesh/refine/domain_canvas.hpp"

#include <cstdio>
#include <exception>
#include <string>

using namespace riemesh;

int main(int argc, char** argv) try {
    const std::string path = argc > 1 ? argv[1] : RIEMESH_SAMPLES_DIR "/key.poly";
    const core::Domain domain = core::readPoly(path);

    // A metric you design would go here (it must cover the domain's bounding box); nullptr = Euclidean.
    const refine::DomainCanvas canvas = refine::makeDomainCanvas(domain, nullptr);

    refine::RefinementOptions opt;
    opt.maxRadiusEdge = refine::radiusEdgeForMinAngle(28.0);  // every angle >= 28 degrees
    opt.maxCircumradius = 0.6;                                // size bound, metric length units
    const refine::RefinementResult r = refine::refineDomain(domain, canvas, opt);

    const core::QualityReport q = core::measureQuality(r.mesh, nullptr);
    std::printf("%s: %zu vertices, %zu triangles, stop: %s\n", path.c_str(), r.mesh.vertexCount(),
                r.mesh.triangleCount(), refine::toString(r.stop));
    std::printf("min angle %.1f deg, mean q %.3f, min q %.3f\n", q.minAngleDeg.min, q.q.mean, q.q.min);

    core::writeSvg("02_mesh_poly.svg", r.mesh);
    core::writeMesh("02_mesh_poly.node", r.mesh);
    std::printf("wrote 02_mesh_poly.svg, 02_mesh_poly.node, 02_mesh_poly.ele\n");
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "02_mesh_poly: %s\n", e.what());
    return 1;
}
