/// \file cmd_adapt.cpp
/// `riemesh adapt MESH --field u.npy|--field-from-mesh K -o OUT [--vertices N | --error E] [--norm p]
/// [--gradation b] [--intersect M2] [--metric-out m.sol]`: one metric-based adaptation step
/// (refine/adapt.hpp): the Lp-optimal metric of the field, the domain mesher on the mesh's
/// boundary with that metric, the unit-mesh recipe; prints predicted and achieved complexity,
/// unit-edge share and quality.

#include "metric_design.hpp"
#include "outputs.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_io.hpp"
#include "riemesh/core/metric_io.hpp"
#include "riemesh/refine/adapt.hpp"

#include <cstdio>
#include <memory>

namespace riemesh::cli {

namespace {

struct AdaptArgs {
    std::string input, output, metricOut, field, method = refine::toString(refine::AdaptOptions{}.method);
    int attribute = -1;
    double vertices = 0, error = 0, norm = 2, gradation = 0, hmin = 0, hmax = 0;
    std::vector<std::string> intersect;
};

/// With -v: one part's wall clock and processor time (on stderr).
void reportPart(const Context& ctx, const std::string& name, double wall, double cpu) {
    char line[48];
    std::snprintf(line, sizeof line, " (cpu %.3f s)", cpu);
    Stage::report(ctx, "adapt: " + name + line, wall);
}

/// With -v: the optimisation steps of the mesher or of --method remesh.
void reportSteps(const refine::MeshOptimizationResult& r, const Context& ctx) {
    for (const refine::OptimizationStepRecord& s : r.steps)
        reportPart(ctx, refine::toString(s.step), s.seconds, s.cpuSeconds);
}

/// With -v: the time of each part of the step and, for --method remesh, what each remeshing
/// round did (on stderr).
void reportParts(const refine::AdaptResult& r, const Context& ctx) {
    reportPart(ctx, "metric", r.seconds.metric, r.cpuSeconds.metric);
    writeLines(stderr, "riemesh: adapt: " + std::to_string(r.normalisationRounds) + " normalisation rounds, " +
                           std::to_string(r.gradation.sweeps) + " gradation sweeps in the last\n");
    reportPart(ctx, "metric on the canvas", r.seconds.grid, r.cpuSeconds.grid);
    if (r.remesh) {
        reportSteps(*r.remesh, ctx);
        const auto rounds = [&](const refine::RemeshResult& remesh, const char* level) {
            for (const refine::RemeshRound& round : remesh.rounds)
                writeLines(stderr, std::string("riemesh: adapt: remesh round (") + level +
                                       "): " + std::to_string(round.splits) + " splits, " +
                                       std::to_string(round.collapses) + " collapses, " + std::to_string(round.flips) +
                                       " flips, " + std::to_string(round.triangles) + " triangles\n");
        };
        for (const refine::RemeshResult& coarse : r.remesh->coarseRemesh) rounds(coarse, "coarse level");
        if (r.remesh->remesh) rounds(*r.remesh->remesh, "target");
    } else {
        reportPart(ctx, "mesher", r.seconds.mesh, r.cpuSeconds.mesh);
        Stage::report(ctx, "adapt: mesher: refinement", r.mesher.seconds.refine);
        if (r.mesher.optimization) reportSteps(*r.mesher.optimization, ctx);
        if (r.mesher.repair) reportSteps(*r.mesher.repair, ctx);
    }
    reportPart(ctx, "quality", r.seconds.quality, r.cpuSeconds.quality);
}

void run(const AdaptArgs& a, const Context& ctx) {
    if (a.field.empty() == (a.attribute < 0)) throw UsageError("adapt: give exactly one of --field, --field-from-mesh");
    if (a.gradation != 0 && !(a.gradation > 1)) throw UsageError("adapt: --gradation must be > 1");
    if (a.vertices > 0 && a.error > 0) throw UsageError("adapt: give at most one of --vertices, --error");
    core::meshFormatOf(a.output);
    if (!a.metricOut.empty() && !core::isMeshMetricPath(a.metricOut))
        throw UsageError("adapt: --metric-out must name a .sol, .msh or .node file, got '" + a.metricOut + "'");
    core::TriMesh mesh;
    std::vector<core::MeshMetric> others;
    {
        Stage s(ctx, "read " + a.input);
        mesh = core::readMesh(a.input);
        for (const std::string& f : a.intersect) others.push_back(core::readMeshMetric(f, a.input));
    }
    const std::vector<double> u = meshField(mesh, a.input, a.field, a.attribute);
    refine::AdaptOptions o;
    o.metric.p = a.norm;
    o.metric.vertices = a.vertices > 0 ? a.vertices : double(mesh.vertices.size());
    o.metric.error = a.error;
    o.metric.hmin = a.hmin;
    if (a.hmax > 0) o.metric.hmax = a.hmax;
    o.gradation = a.gradation;
    o.method = refine::parseAdaptMethod(a.method);
    refine::AdaptResult r;
    {
        Stage s(ctx, "adapt");
        r = refine::adaptMesh(mesh, u, others, o);
    }
    if (ctx.verbose) reportParts(r, ctx);
    {
        Stage s(ctx, "write");
        OutputSet out;
        out.write(a.output, [&] { core::writeMesh(a.output, r.mesh); });
        out.write(a.metricOut, [&] { core::writeMeshMetric(a.metricOut, r.metric); });
        out.commit();
    }
    std::printf(
        "%s -> %s: predicted %.0f vertices, achieved %zu (%+.1f %%), %zu triangles; predicted L%g error %.3g; unit "
        "edges %.2f %%, mean q %.3f, min q %.3f",
        a.input.c_str(), a.output.c_str(), r.predictedVertices, r.mesh.vertexCount(),
        100 * (double(r.mesh.vertexCount()) / r.predictedVertices - 1), r.mesh.triangleCount(), a.norm,
        r.predictedError, 100 * r.unitEdgeShare, r.meanQuality, r.minQuality);
    if (a.gradation > 0)
        std::printf("; gradation %.3g made %zu tensors finer", a.gradation, r.gradation.changedTensors);
    std::printf("\n");
}

}  // namespace

void registerAdapt(CLI::App& app, const Context& ctx) {
    auto a = std::make_shared<AdaptArgs>();
    CLI::App* cmd = app.add_subcommand(
        "adapt",
        "One adaptation step: Lp-optimal metric of a field on a mesh, then a unit mesh of it on the same "
        "domain");
    cmd->add_option("mesh", a->input, "input mesh (.mesh, .msh, .node/.ele) carrying the field")->required();
    cmd->add_option("--field", a->field, "the field: a .npy with one value per vertex");
    cmd->add_option("--field-from-mesh", a->attribute, "the field: vertex attribute K of the mesh (from 0)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("-o,--output", a->output, "adapted mesh; the format follows the extension")->required();
    cmd->add_option("-n,--vertices", a->vertices,
                    "target vertices N of the final metric, after intersection and gradation (default: the input's "
                    "vertex count)")
        ->check(CLI::Range(3.0, 1e8));
    cmd->add_option("--error", a->error,
                    "instead of N: target Lp norm of the interpolation error of the field (continuous mesh model; "
                    "intersection and gradation only lower it)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--norm", a->norm, "p of the Lp interpolation error the metric is optimal for (default 2)")
        ->check(CLI::Range(1.0, 1e6));
    cmd->add_option("--gradation", a->gradation, "gradation factor beta > 1 (sizes grow at most 1 + l ln beta)");
    cmd->add_option("--hmin", a->hmin, "smallest size, physical units")->check(CLI::NonNegativeNumber);
    cmd->add_option("--hmax", a->hmax, "largest size, physical units (0 = none)")->check(CLI::NonNegativeNumber);
    cmd->add_option("--intersect", a->intersect, "intersect with these metrics on the input mesh (.sol, .msh, .node)");
    cmd->add_option("--method", a->method,
                    "mesher (default: the domain mesher on the boundary, then the unit-mesh steps) | remesh (the "
                    "steps on the input mesh itself: much faster on large meshes)")
        ->check(namedValue(refine::parseAdaptMethod));
    cmd->add_option("--metric-out", a->metricOut, "write the metric on the input mesh (.sol, .msh or .node)");
    cmd->callback([a, &ctx]() { run(*a, ctx); });
}

}  // namespace riemesh::cli
