// libFuzzer target: Triangle .node/.ele/.edge and gmsh .msh readers, then every writer.
// Input: the first byte picks the reader; for Triangle the rest is split at '@' bytes into
// the .node, .ele and (optional) .edge texts.

#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_io.hpp"

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

using namespace riemesh::core;

namespace {

void writeAll(const TriMesh& m) {
    std::ostringstream a, b, c, d, e, f;
    writeTriangleNode(a, m);
    writeTriangleEle(b, m);
    writeGmsh(c, m);
    writeVtk(d, m);
    writeObj(e, m);
    writeSvg(f, m);
    std::istringstream node(a.str()), ele(b.str());
    const TriMesh back = parseTriangleMesh(node, "rt.node", ele, "rt.ele");
    if (back.vertices != m.vertices || back.triangles != m.triangles || back.attributes != m.attributes) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
    try {
        if (data[0] & 1) {
            std::istringstream in(text);
            writeAll(parseGmsh(in, "fuzz.msh"));
        } else {
            const std::size_t p = text.find('@');
            const std::size_t q = p == std::string::npos ? p : text.find('@', p + 1);
            std::istringstream node(text.substr(0, p));
            std::istringstream ele(p == std::string::npos ? "" : text.substr(p + 1, q == std::string::npos ? q : q - p - 1));
            std::istringstream edge(q == std::string::npos ? "" : text.substr(q + 1));
            writeAll(parseTriangleMesh(node, "fuzz.node", ele, "fuzz.ele", q == std::string::npos ? nullptr : &edge,
                                       "fuzz.edge"));
        }
    } catch (const InputError&) {
    }
    return 0;
}
