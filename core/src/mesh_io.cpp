// Mesh file dispatch by extension, and the Triangle .node/.ele/.edge format.

#include "riemesh/core/mesh_io.hpp"

#include "riemesh/core/atomic_file.hpp"
#include "riemesh/core/error.hpp"

#include "mesh_io_detail.hpp"
#include "text_records.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>

namespace riemesh::core {

namespace fs = std::filesystem;

namespace {

const char* kSupported =
    "supported mesh formats: .node/.ele (Triangle), .msh (gmsh 4.1), .mesh (MEDIT), .vtk, .obj, .svg";

std::string lowerExtension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

std::string withExtension(const std::string& path, const char* ext) {
    return fs::path(path).replace_extension(ext).string();
}

/// Vertex index of file number v, or (validate == false) the out-of-range index kept for checkMesh.
int eleCorner(const detail::RecordReader& r, long v, long num, int firstIndex, std::size_t nv, bool validate) {
    if (v >= firstIndex && v - firstIndex < long(nv)) return int(v - firstIndex);
    if (validate)
        r.fail("triangle " + std::to_string(num) + " uses vertex " + std::to_string(v) + "; the .node file has " +
               std::to_string(nv) + " vertices (numbered from " + std::to_string(firstIndex) + ")");
    return int(std::clamp<long>(v - firstIndex, -1, INT32_MAX));
}

void readEle(detail::RecordReader& r, TriMesh& m, int firstIndex, bool validate) {
    const auto& h = r.next("the triangle header '<#triangles> <nodes per triangle> <#attributes>'");
    const std::size_t n = r.toCount(h[0], "number of triangles");
    const std::size_t corners = h.size() > 1 ? r.toCount(h[1], "nodes per triangle") : 3;
    if (corners != 3 && corners != 6) r.fail("nodes per triangle must be 3 or 6, got " + std::to_string(corners));
    const std::size_t attrs = h.size() > 2 ? r.toCount(h[2], "number of triangle attributes", 1000) : 0;
    if (h.size() > 3) r.fail("the triangle header has 3 fields, got " + std::to_string(h.size()));
    const std::size_t fields = 1 + corners + attrs;
    const std::size_t nv = m.vertices.size();
    long first = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const auto& t = r.next("triangle " + std::to_string(i) + " of " + std::to_string(n));
        r.require(fields, "'<triangle #> <corner> <corner> <corner>" +
                              std::string(corners == 6 ? " <3 more nodes>" : "") + (attrs ? " <attributes...>'" : "'"));
        if (t.size() > fields)
            r.fail("expected " + std::to_string(fields) + " fields, got " + std::to_string(t.size()));
        const long num = r.toLong(t[0], "triangle number");
        if (i == 0 && num != 0 && num != 1)
            r.fail("the first triangle must be numbered 0 or 1, got " + std::to_string(num));
        if (i == 0) first = num;
        if (num != first + long(i))
            r.fail("triangle numbers must be consecutive: expected " + std::to_string(first + long(i)) + ", got " +
                   std::to_string(num));
        std::array<int, 3> tri{};
        for (std::size_t k = 0; k < corners; ++k) {
            const int v = eleCorner(r, r.toLong(t[1 + k], "vertex number"), num, firstIndex, nv, validate);
            if (k < 3) tri[k] = v;
        }
        for (std::size_t k = 0; k < attrs; ++k) {
            const double a = r.toDouble(t[1 + corners + k], "triangle attribute");
            if (k == 0) m.triangleAttributes.push_back(a);  // the regional attribute; further ones are not kept
        }
        m.triangles.push_back(tri);
    }
    if (!r.atEnd()) {
        r.next("");
        r.fail("unexpected content after the triangle list");
    }
}

std::unique_ptr<std::ifstream> openIn(const std::string& path, bool binary = false) {
    auto in = std::make_unique<std::ifstream>(path, binary ? std::ios::in | std::ios::binary : std::ios::in);
    if (!*in) throw InputError(path + ": cannot open file");
    return in;
}

}  // namespace

namespace detail {

void requireWritable(const TriMesh& m, const std::string& what) {
    const int n = int(m.vertices.size());
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
        for (int v : m.triangles[t])
            if (v < 0 || v >= n)
                throw InputError(what + ": triangle " + std::to_string(t) + " uses vertex " + std::to_string(v) +
                                 "; the mesh has " + std::to_string(n) + " vertices");
    for (std::size_t e = 0; e < m.edges.size(); ++e)
        if (m.edges[e].a < 0 || m.edges[e].a >= n || m.edges[e].b < 0 || m.edges[e].b >= n)
            throw InputError(what + ": edge " + std::to_string(e) + " uses a vertex out of range");
    if (m.attributeCount < 0 || m.attributes.size() != m.vertices.size() * std::size_t(m.attributeCount))
        throw InputError(what + ": " + std::to_string(m.attributes.size()) + " attribute values for " +
                         std::to_string(n) + " vertices x " + std::to_string(m.attributeCount));
    if (!m.vertexMarkers.empty() && m.vertexMarkers.size() != m.vertices.size())
        throw InputError(what + ": " + std::to_string(m.vertexMarkers.size()) + " vertex markers for " +
                         std::to_string(n) + " vertices");
    if (!m.triangleAttributes.empty() && m.triangleAttributes.size() != m.triangles.size())
        throw InputError(what + ": " + std::to_string(m.triangleAttributes.size()) + " triangle attributes for " +
                         std::to_string(m.triangles.size()) + " triangles");
    for (const Point2& p : m.vertices)
        if (!p.allFinite()) throw InputError(what + ": a vertex is not finite");
}

void checkReadMesh(const TriMesh& m, const std::string& source, const MeshReadOptions& options) {
    if (options.validate) validateMesh(m, source, true);
}

}  // namespace detail

MeshFormat meshFormatOf(const std::string& path) {
    const std::string ext = lowerExtension(path);
    if (ext == ".node" || ext == ".ele") return MeshFormat::Triangle;
    if (ext == ".msh") return MeshFormat::Gmsh;
    if (ext == ".mesh") return MeshFormat::Medit;
    if (ext == ".vtk") return MeshFormat::Vtk;
    if (ext == ".obj") return MeshFormat::Obj;
    if (ext == ".svg") return MeshFormat::Svg;
    throw InputError(path + ": unknown mesh file extension '" + ext + "'; " + kSupported);
}

TriMesh parseTriangleMesh(std::istream& node, const std::string& nodeSource, std::istream& ele,
                          const std::string& eleSource, std::istream* edge, const std::string& edgeSource,
                          const MeshReadOptions& options) {
    TriMesh m;
    detail::RecordReader nr(node, nodeSource);
    detail::VertexSection v = detail::readVertexSection(nr, false);
    if (!nr.atEnd()) {
        nr.next("");
        nr.fail("unexpected content after the vertex list");
    }
    m.vertices = std::move(v.points);
    m.attributeCount = v.attributeCount;
    m.attributes = std::move(v.attributes);
    if (v.hasMarkers) m.vertexMarkers = std::move(v.markers);
    detail::RecordReader er(ele, eleSource);
    readEle(er, m, v.firstIndex, options.validate);
    if (edge) {
        detail::RecordReader gr(*edge, edgeSource);
        detail::SegmentSection s = detail::readSegmentSection(gr, m.vertices.size(), v.firstIndex, "edge");
        if (!gr.atEnd()) {
            gr.next("");
            gr.fail("unexpected content after the edge list");
        }
        for (std::size_t i = 0; i < s.ends.size(); ++i)
            m.edges.push_back({s.ends[i][0], s.ends[i][1], s.hasMarkers ? s.markers[i] : 1});
    }
    detail::checkReadMesh(m, eleSource, options);
    return m;
}

TriMesh readMesh(const std::string& path, const MeshReadOptions& options) {
    switch (meshFormatOf(path)) {
        case MeshFormat::Triangle: {
            const std::string nodePath = withExtension(path, ".node"), elePath = withExtension(path, ".ele");
            const std::string edgePath = withExtension(path, ".edge");
            auto node = openIn(nodePath);
            auto ele = openIn(elePath);
            std::unique_ptr<std::ifstream> edge;
            if (fs::exists(edgePath)) edge = openIn(edgePath);
            return parseTriangleMesh(*node, nodePath, *ele, elePath, edge.get(), edgePath, options);
        }
        case MeshFormat::Gmsh: {
            auto in = openIn(path);
            return parseGmsh(*in, path, options);
        }
        case MeshFormat::Medit: {
            auto in = openIn(path);
            return parseMedit(*in, path, options);
        }
        default:
            throw InputError(path + ": cannot read " + lowerExtension(path) +
                             " files (riemesh only writes them); readable mesh formats: .node/.ele, .msh, .mesh");
    }
}

void writeTriangleNode(std::ostream& out, const TriMesh& m) {
    detail::requireWritable(m, "node");
    const bool markers = !m.vertexMarkers.empty();
    out << "# written by riemesh\n"
        << m.vertices.size() << " 2 " << m.attributeCount << " " << (markers ? 1 : 0) << "\n";
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
        out << i << " " << detail::formatDouble(m.vertices[i].x()) << " " << detail::formatDouble(m.vertices[i].y());
        for (int k = 0; k < m.attributeCount; ++k) out << " " << detail::formatDouble(m.attribute(i, k));
        if (markers) out << " " << m.vertexMarkers[i];
        out << "\n";
    }
}

void writeTriangleEle(std::ostream& out, const TriMesh& m) {
    detail::requireWritable(m, "ele");
    const bool attr = !m.triangleAttributes.empty();
    out << "# written by riemesh\n" << m.triangles.size() << " 3 " << (attr ? 1 : 0) << "\n";
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
        out << t << " " << m.triangles[t][0] << " " << m.triangles[t][1] << " " << m.triangles[t][2];
        if (attr) out << " " << detail::formatDouble(m.triangleAttributes[t]);
        out << "\n";
    }
}

void writeTriangleEdge(std::ostream& out, const TriMesh& m) {
    detail::requireWritable(m, "edge");
    out << "# written by riemesh\n" << m.edges.size() << " 1\n";
    for (std::size_t e = 0; e < m.edges.size(); ++e)
        out << e << " " << m.edges[e].a << " " << m.edges[e].b << " " << m.edges[e].marker << "\n";
}

void writeMesh(const std::string& path, const TriMesh& mesh, const MeshWriteOptions& o) {
    const MeshFormat f = meshFormatOf(path);
    detail::requireWritable(mesh, path);
    if (f == MeshFormat::Triangle) {
        AtomicFile node(withExtension(path, ".node")), ele(withExtension(path, ".ele"));
        writeTriangleNode(node.stream(), mesh);
        writeTriangleEle(ele.stream(), mesh);
        // NAME.edge is written when there are edges, and also (empty) when one already exists,
        // so a stale .edge of an earlier mesh cannot be read back with this one.
        std::unique_ptr<AtomicFile> edge;
        if (!mesh.edges.empty() || fs::exists(withExtension(path, ".edge"))) {
            edge = std::make_unique<AtomicFile>(withExtension(path, ".edge"));
            writeTriangleEdge(edge->stream(), mesh);
        }
        node.commit();
        ele.commit();
        if (edge) edge->commit();
        return;
    }
    writeFileAtomically(path, [&](std::ostream& out) {
        switch (f) {
            case MeshFormat::Gmsh:
                writeGmsh(out, mesh, o);
                break;
            case MeshFormat::Medit:
                writeMedit(out, mesh);
                break;
            case MeshFormat::Vtk:
                writeVtk(out, mesh, o);
                break;
            case MeshFormat::Obj:
                writeObj(out, mesh, o);
                break;
            default:
                writeSvg(out, mesh, o.svg);
                break;
        }
    });
}

}  // namespace riemesh::core
