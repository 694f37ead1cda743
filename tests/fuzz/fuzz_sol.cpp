// libFuzzer target: the MEDIT .sol metric reader, then the mesh metric built from what it read.
// Input: the first byte is the mesh's vertex count (0-255), the rest the .sol text; the mesh is
// a fan of triangles around vertex 0 with its other vertices on a circle.

#include "riemesh/core/error.hpp"
#include "riemesh/core/metric_io.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>

using namespace riemesh::core;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::size_t n = data[0];
    std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
    try {
        const std::vector<Tensor2> t = parseSol(in, "fuzz.sol", n);
        if (t.size() != n) std::abort();
        for (const Tensor2& m : t)
            if (!m.isSPD()) std::abort();
        if (n < 3) return 0;
        TriMesh mesh;
        mesh.vertices.push_back({0, 0});
        for (std::size_t i = 1; i < n; ++i) {
            const double a = 2 * M_PI * double(i) / double(n);
            mesh.vertices.push_back({std::cos(a), std::sin(a)});
        }
        for (int i = 1; i + 1 < int(n); ++i) mesh.triangles.push_back({0, i, i + 1});
        const MeshMetric metric(mesh, t);
        const Tensor2 m = metric.at({0.1, 0.05});
        if (!m.isFinite()) std::abort();
        std::ostringstream out;
        writeSol(out, t);
        std::istringstream back(out.str());
        if (parseSol(back, "rt.sol", n) != t) std::abort();
    } catch (const InputError&) {}
    return 0;
}
