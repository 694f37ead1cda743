// Metric files on meshes: dispatch by extension, attributes <-> tensors.

#include "riemesh/core/metric_io.hpp"

#include "riemesh/core/atomic_file.hpp"
#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_io.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace riemesh::core {

namespace fs = std::filesystem;

namespace {

std::string lowerExtension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

}  // namespace

bool isMeshMetricPath(const std::string& path) {
    const std::string ext = lowerExtension(path);
    return ext == ".sol" || ext == ".msh" || ext == ".node" || ext == ".ele";
}

std::vector<Tensor2> metricFromAttributes(const TriMesh& mesh, const std::string& source) {
    if (mesh.attributeCount != 3 && mesh.attributeCount != 1)
        throw InputError(source + ": a metric needs 3 values per vertex (m11 m12 m22) or 1 (a size); the file has " +
                         std::to_string(mesh.attributeCount));
    std::vector<Tensor2> t(mesh.vertices.size());
    for (std::size_t v = 0; v < t.size(); ++v) {
        if (mesh.attributeCount == 1) {
            const double h = mesh.attribute(v, 0);
            if (!(h > 0) || !std::isfinite(h))
                throw InputError(source + ": the size " + std::to_string(h) + " at vertex " + std::to_string(v) +
                                 " is not positive");
            t[v] = Tensor2::isotropic(1.0 / h);
        } else {
            t[v] = Tensor2(mesh.attribute(v, 0), mesh.attribute(v, 1), mesh.attribute(v, 2));
        }
    }
    return t;
}

TriMesh withMetricAttributes(const MeshMetric& metric) {
    TriMesh m = metric.mesh();
    m.attributeCount = 3;
    m.attributes.clear();
    m.attributes.reserve(3 * m.vertices.size());
    for (const Tensor2& t : metric.tensors()) m.attributes.insert(m.attributes.end(), {t.m11, t.m12, t.m22});
    return m;
}

MeshMetric readMeshMetric(const std::string& path, const std::string& meshPath) {
    if (!isMeshMetricPath(path))
        throw InputError(path + ": unknown metric file extension '" + lowerExtension(path) +
                         "'; metrics on meshes are .sol (with a .mesh), .msh or .node");
    if (lowerExtension(path) == ".sol") {
        const std::string mp = meshPath.empty() ? fs::path(path).replace_extension(".mesh").string() : meshPath;
        if (!fs::exists(mp))
            throw InputError(path + ": the mesh of this .sol, " + mp +
                             ", does not exist (give it with the mesh option)");
        TriMesh mesh = readMesh(mp);
        std::ifstream in(path);
        if (!in) throw InputError(path + ": cannot open for reading");
        std::vector<Tensor2> t = parseSol(in, path, mesh.vertices.size());
        return MeshMetric(std::move(mesh), std::move(t), path);
    }
    TriMesh mesh = readMesh(path);
    std::vector<Tensor2> t = metricFromAttributes(mesh, path);
    if (!meshPath.empty()) {
        const TriMesh other = readMesh(meshPath);
        if (other.vertices.size() != mesh.vertices.size())
            throw InputError(path + ": the metric's mesh has " + std::to_string(mesh.vertices.size()) + " vertices, " +
                             meshPath + " has " + std::to_string(other.vertices.size()));
    }
    mesh.attributeCount = 0;
    mesh.attributes.clear();
    return MeshMetric(std::move(mesh), std::move(t), path);
}

void writeMeshMetric(const std::string& path, const MeshMetric& metric) {
    if (!isMeshMetricPath(path))
        throw InputError(path + ": unknown metric file extension '" + lowerExtension(path) +
                         "'; metrics on meshes are written as .sol, .msh or .node");
    if (lowerExtension(path) == ".sol") {
        writeFileAtomically(path, [&](std::ostream& out) { writeSol(out, metric.tensors()); });
        return;
    }
    MeshWriteOptions o;
    o.title = "riemesh metric (m11 m12 m22)";
    writeMesh(path, withMetricAttributes(metric), o);
}

}  // namespace riemesh::core
