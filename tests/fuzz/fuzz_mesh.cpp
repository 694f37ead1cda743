// libFuzzer target: Triangle .node/.ele/.edge, gmsh .msh and MEDIT .mesh readers, then every
// writer; or, unvalidated (MeshReadOptions::validate = false), checkMesh and measureQuality on
// whatever the reader kept. Input: bit 0 of the first byte picks gmsh, bit 2 MEDIT (else
// Triangle), bit 1 the unvalidated read; for Triangle the rest is split at '@' bytes into the
// .node, .ele and (optional) .edge texts.

#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_io.hpp"
#include "riemesh/core/mesh_quality.hpp"

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

using namespace riemesh::core;

namespace {

void writeAll(const TriMesh& m) {
    std::ostringstream a, b, c, d, e, f, g;
    writeTriangleNode(a, m);
    writeTriangleEle(b, m);
    writeGmsh(c, m);
    writeVtk(d, m);
    writeObj(e, m);
    writeSvg(f, m);
    writeMedit(g, m);
    std::istringstream medit(g.str());
    const TriMesh fromMedit = parseMedit(medit, "rt.mesh");
    if (fromMedit.vertices != m.vertices || fromMedit.triangles != m.triangles) std::abort();
    std::istringstream node(a.str()), ele(b.str());
    const TriMesh back = parseTriangleMesh(node, "rt.node", ele, "rt.ele");
    if (back.vertices != m.vertices || back.triangles != m.triangles || back.attributes != m.attributes) std::abort();
}

/// A broken mesh must be diagnosable and measurable: every triangle measured or skipped.
void diagnose(const TriMesh& m) {
    const MeshCheck c = checkMesh(m);
    if (c.ok() != c.summary().empty()) std::abort();
    const QualityReport q = measureQuality(m, nullptr);
    if (q.measuredTriangles + q.skippedTriangles != m.triangles.size() || q.triangles.size() != m.triangles.size())
        std::abort();
}

TriMesh parse(const std::string& text, std::uint8_t mode, const MeshReadOptions& options) {
    if (mode & 4) {
        std::istringstream in(text);
        return parseMedit(in, "fuzz.mesh", options);
    }
    if (mode & 1) {
        std::istringstream in(text);
        return parseGmsh(in, "fuzz.msh", options);
    }
    const std::size_t p = text.find('@');
    const std::size_t q = p == std::string::npos ? p : text.find('@', p + 1);
    std::istringstream node(text.substr(0, p));
    std::istringstream ele(p == std::string::npos ? "" : text.substr(p + 1, q == std::string::npos ? q : q - p - 1));
    std::istringstream edge(q == std::string::npos ? "" : text.substr(q + 1));
    return parseTriangleMesh(node, "fuzz.node", ele, "fuzz.ele", q == std::string::npos ? nullptr : &edge, "fuzz.edge",
                             options);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
    const bool unvalidated = (data[0] & 2) != 0;
    try {
        const TriMesh m = parse(text, data[0], {.validate = !unvalidated});
        if (unvalidated)
            diagnose(m);
        else
            writeAll(m);
    } catch (const InputError&) {}
    return 0;
}
