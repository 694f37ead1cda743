#include "metric_design.hpp"

#include "outputs.hpp"

#include "riemesh/core/mesh_io.hpp"
#include "riemesh/core/metric_io.hpp"
#include "riemesh/core/metric_ops.hpp"
#include "riemesh/core/metric_svg.hpp"
#include "riemesh/core/npy.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace riemesh::cli {

namespace {

std::string lowerExtension(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

}  // namespace

std::vector<double> meshField(const core::TriMesh& mesh, const std::string& meshPath, const std::string& field,
                              int attribute) {
    if (!field.empty()) {
        const core::NpyArray f = core::readNpy(field);
        if (f.values.size() != mesh.vertices.size())
            throw core::InputError(field + ": " + std::to_string(f.values.size()) + " values for the " +
                                   std::to_string(mesh.vertices.size()) + " vertices of " + meshPath);
        return f.values;
    }
    if (attribute >= mesh.attributeCount)
        throw core::InputError(meshPath + ": --field-from-mesh " + std::to_string(attribute) + ": the mesh has " +
                               std::to_string(mesh.attributeCount) + " vertex attributes");
    std::vector<double> v(mesh.vertices.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = mesh.attribute(i, attribute);
    return v;
}

bool isMeshInput(const std::string& path) {
    const std::string e = lowerExtension(path);
    return e == ".mesh" || e == ".msh" || e == ".node" || e == ".ele";
}

void addMeshDesignOptions(CLI::App* cmd, MeshDesignArgs& a) {
    const char* g = "Metric design on a mesh (input .mesh, .msh or .node/.ele; -o .sol, .msh or .node)";
    cmd->add_option("--field", a.field, "mesh input: a .npy of one value per vertex, the field to adapt to")->group(g);
    cmd->add_option("--field-from-mesh", a.attribute, "mesh input: the field is vertex attribute K (from 0)")
        ->check(CLI::NonNegativeNumber)
        ->group(g);
    cmd->add_flag("--implied", a.implied, "mesh input: the mesh's implied metric (a unit mesh of it)")->group(g);
    cmd->add_option("--norm", a.norm, "mesh input: p of the Lp interpolation error (default 2)")
        ->check(CLI::Range(1.0, 1e6))
        ->group(g);
    cmd->add_option("--error", a.error,
                    "mesh input: normalise the Lp metric to this Lp interpolation error of the field instead of "
                    "to -n")
        ->check(CLI::PositiveNumber)
        ->group(g);
    cmd->add_option("--hmin", a.hmin, "mesh input: smallest size, physical units")
        ->check(CLI::NonNegativeNumber)
        ->group(g);
    cmd->add_option("--hmax", a.hmax, "mesh input: largest size, physical units (0 = none)")
        ->check(CLI::NonNegativeNumber)
        ->group(g);
    cmd->add_option("--intersect", a.intersect, "mesh input: intersect with these metrics on the same mesh")->group(g);
    cmd->add_option("--gradation", a.gradation,
                    "mesh input: gradation factor beta > 1 (sizes grow at most "
                    "1 + l ln beta over a metric length l)")
        ->group(g);
    cmd->add_option("--svg", a.svg, "mesh input: draw the metric as ellipses (half its unit balls) over the mesh")
        ->group(g);
}

void runMeshDesign(const std::string& meshPath, const std::string& output, double vertices, const MeshDesignArgs& a,
                   const Context& ctx) {
    const int sources = int(!a.field.empty()) + int(a.attribute >= 0) + int(a.implied);
    if (sources != 1)
        throw UsageError("metric: with a mesh input give exactly one of --field, --field-from-mesh, --implied");
    if (!core::isMeshMetricPath(output) || lowerExtension(output) == ".ele")
        throw UsageError("metric: with a mesh input -o must name a .sol, .msh or .node file, got '" + output + "'");
    if (a.gradation != 0 && !(a.gradation > 1)) throw UsageError("metric: --gradation must be > 1");
    if (a.error > 0 && (a.implied || vertices > 0))
        throw UsageError("metric: --error goes with --field or --field-from-mesh and without -n");
    requireExtension("metric", a.svg, ".svg", "--svg");
    requireExtension("metric", a.png, ".png", "--png");
    if (!a.png.empty() && !a.drawPng) throw UsageError("metric: --png needs the imaging module");
    core::TriMesh mesh;
    {
        Stage s(ctx, "read " + meshPath);
        mesh = core::readMesh(meshPath);
    }
    core::MeshMetric m;
    {
        Stage s(ctx, "metric");
        if (a.implied) {
            m = core::impliedMetric(mesh);
            if (vertices > 0) {  // sqrt(det(s M)) = s sqrt(det M): scale the complexity to N sqrt(3) / 2
                const double s = vertices * std::sqrt(3.0) / 2 / core::metricComplexity(m);
                std::vector<core::Tensor2> t = m.tensors();
                for (core::Tensor2& x : t) x = x * s;
                m = core::MeshMetric(m.mesh(), std::move(t));
            }
        } else {
            core::LpMetricOptions o;
            o.p = a.norm;
            o.error = a.error;
            o.vertices = vertices > 0 ? vertices : double(mesh.vertices.size());
            o.hmin = a.hmin;
            if (a.hmax > 0) o.hmax = a.hmax;
            m = core::lpMetric(mesh, meshField(mesh, meshPath, a.field, a.attribute), o);
        }
        for (const std::string& other : a.intersect)
            m = core::intersectMetrics(m, core::readMeshMetric(other, lowerExtension(other) == ".sol" ? meshPath : ""));
    }
    core::GradationStats gs;
    if (a.gradation > 0) {
        Stage s(ctx, "gradation");
        core::GradedMeshMetric g = core::gradeMetric(m, {.beta = a.gradation});
        m = std::move(g.metric);
        gs = g.stats;
    }
    {
        Stage s(ctx, "write " + output);
        OutputSet out;
        out.write(output, [&] { core::writeMeshMetric(output, m); });
        out.write(a.svg, [&] { core::writeMetricSvg(a.svg, m); });
        out.write(a.png, [&] { a.drawPng(a.png, m); });
        out.commit();
    }
    const double c = core::metricComplexity(m);
    const double inside = 2 * c / std::sqrt(3.0), predicted = core::predictedVertices(m.mesh(), m.tensors());
    std::printf(
        "%s: %s metric on %zu vertices, complexity %.1f (predicted %.0f vertices: 2 C / sqrt(3) = %.0f, "
        "boundary %.0f)",
        meshPath.c_str(), a.implied ? "implied" : "Lp", mesh.vertices.size(), c, predicted, inside, predicted - inside);
    if (a.gradation > 0)
        std::printf(", gradation %.3g: %zu tensors finer, %d sweeps", a.gradation, gs.changedTensors, gs.sweeps);
    std::printf(" -> %s\n", output.c_str());
}

}  // namespace riemesh::cli
