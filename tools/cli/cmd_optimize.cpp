/// \file cmd_optimize.cpp
/// `riemesh optimize IN -o OUT [--metric ...] [--remesh L] [--flips] [--odt N | --cpt N]
/// [--angles MIN,MAX]`: mesh optimisation in a metric (refine/: remeshing.hpp, edge_flips.hpp,
/// smoothing.hpp, angle_bounds.hpp), in that order. Refuses invalid meshes (core::validateMesh).

#include "command.hpp"
#include "metric_spec.hpp"
#include "quality_json.hpp"

#include "riemesh/core/atomic_file.hpp"
#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_io.hpp"
#include "riemesh/refine/angle_bounds.hpp"
#include "riemesh/refine/edge_flips.hpp"
#include "riemesh/refine/remeshing.hpp"
#include "riemesh/refine/smoothing.hpp"

#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

namespace riemesh::cli {

namespace {

struct OptimizeArgs {
    std::string input, output, angles, report;
    MetricArgs metric;
    int odt = 0, cpt = 0, remeshRounds = 10;
    bool flips = false;
    double remesh = 0;
    refine::TopologyOptions topology;
};

void parseAngles(const std::string& text, refine::AngleBoundsOptions& o) {
    std::istringstream in(text);
    char comma = 0;
    if (!(in >> o.minAngleDeg >> comma >> o.maxAngleDeg) || comma != ',' || !(in >> std::ws).eof())
        throw UsageError("optimize: --angles must be MIN,MAX in degrees (e.g. 25,120), got '" + text + "'");
}

void printQuality(const char* when, const core::QualityReport& q, bool withLengths) {
    std::printf("  %-7s %zu vertices, %zu triangles; q min %.4f mean %.4f; angles %.2f..%.2f deg", when, q.vertices,
                q.triangleCount, q.q.min, q.q.mean, q.minAngleDeg.min, q.maxAngleDeg.max);
    if (withLengths) std::printf("; edges near target %.2f %%", 100 * q.shareEdgesNearTarget);
    std::printf("\n");
}

/// Runs the requested steps in order; returns one JSON object per step.
nlohmann::json runSteps(const OptimizeArgs& a, refine::HalfEdgeMesh& m, const core::MetricField* metric,
                        const Context& ctx) {
    nlohmann::json steps = nlohmann::json::array();
    if (a.remesh > 0) {
        Stage s(ctx, "remesh");
        refine::RemeshOptions o;
        o.targetLength = a.remesh;
        o.maxIterations = a.remeshRounds;
        o.topology = a.topology;
        const refine::RemeshResult r = refine::Remesher(m, metric, o).run();
        std::size_t splits = 0, collapses = 0, flips = 0;
        for (const auto& round : r.rounds) splits += round.splits, collapses += round.collapses, flips += round.flips;
        std::printf("  remesh to L = %g: %d rounds (%s), %zu splits, %zu collapses, %zu flips\n", a.remesh, r.iterations,
                    toString(r.stop), splits, collapses, flips);
        steps.push_back({{"step", "remesh"}, {"targetLength", a.remesh}, {"rounds", r.iterations},
                         {"stop", toString(r.stop)}, {"splits", splits}, {"collapses", collapses}, {"flips", flips}});
    }
    if (a.flips) {
        Stage s(ctx, "flips");
        refine::FlipOptions valence;
        valence.criterion = refine::FlipCriterion::Valence;
        const refine::FlipResult v = refine::flipEdges(m, metric, valence);
        const refine::FlipResult d = refine::flipEdges(m, metric, refine::FlipOptions{});
        std::printf("  flips: %zu to equalise valences (%s), %zu to the metric Delaunay property (%s)\n", v.flips,
                    toString(v.stop), d.flips, toString(d.stop));
        steps.push_back({{"step", "flips"}, {"valenceFlips", v.flips}, {"delaunayFlips", d.flips}, {"stop", toString(d.stop)}});
    }
    if (a.odt > 0 || a.cpt > 0) {
        Stage s(ctx, a.odt > 0 ? "odt" : "cpt");
        refine::SmoothingOptions o;
        o.method = a.odt > 0 ? refine::SmoothingMethod::Odt : refine::SmoothingMethod::Cpt;
        o.maxIterations = a.odt > 0 ? a.odt : a.cpt;
        const refine::SmoothingResult r = refine::Smoother(m, metric, o).run();
        const char* name = a.odt > 0 ? "odt" : "cpt";
        std::printf("  %s smoothing: %d sweeps (%s), energy %.6g -> %.6g, %zu moves, %zu rejected, %zu flips\n", name,
                    r.iterations, toString(r.stop), r.energies.front(), r.energies.back(), r.moves, r.rejected, r.flips);
        steps.push_back({{"step", name}, {"sweeps", r.iterations}, {"stop", toString(r.stop)}, {"energies", r.energies},
                         {"moves", r.moves}, {"rejected", r.rejected}, {"flips", r.flips}});
    }
    if (!a.angles.empty()) {
        Stage s(ctx, "angles");
        refine::AngleBoundsOptions o;
        parseAngles(a.angles, o);
        const refine::AngleBoundsResult r = refine::removeBadAngles(m, metric, o);
        std::printf("  angles in [%g, %g] deg: %zu -> %zu triangles outside, %d rounds (%s), %zu splits, %zu collapses, "
                    "%zu flips\n",
                    o.minAngleDeg, o.maxAngleDeg, r.badBefore, r.badAfter, r.iterations, toString(r.stop), r.splits,
                    r.collapses, r.flips);
        steps.push_back({{"step", "angles"}, {"badBefore", r.badBefore}, {"badAfter", r.badAfter},
                         {"rounds", r.iterations}, {"stop", toString(r.stop)}});
    }
    return steps;
}

}  // namespace

void registerOptimize(CLI::App& app, const Context& ctx) {
    auto a = std::make_shared<OptimizeArgs>();
    CLI::App* cmd = app.add_subcommand(
        "optimize", "Optimise a mesh in a metric: remesh to a target length, flips, ODT/CPT smoothing, angle repair");
    cmd->add_option("input", a->input, "input mesh (NAME.node / NAME.ele or .msh)")->required();
    cmd->add_option("-o,--output", a->output, "output mesh; the format follows the extension")->required();
    addMetricOptions(*cmd, a->metric, false);
    cmd->add_option("--remesh", a->remesh, "split / collapse / flip / smooth to this edge length in the metric")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--remesh-rounds", a->remeshRounds, "rounds of --remesh")->check(CLI::Range(1, 1000));
    cmd->add_flag("--flips", a->flips, "flip edges to equalise valences, then to the metric Delaunay property");
    CLI::Option* odt = cmd->add_option("--odt", a->odt, "ODT smoothing sweeps (area-weighted circumcentres)")
                           ->check(CLI::Range(0, 100000));
    CLI::Option* cpt = cmd->add_option("--cpt", a->cpt, "CPT smoothing sweeps (area-weighted centroids)")
                           ->check(CLI::Range(0, 100000));
    odt->excludes(cpt);
    cmd->add_option("--angles", a->angles, "repair triangles with angles outside MIN,MAX degrees (in the metric)");
    cmd->add_option("--corner-angle", a->topology.cornerAngleDeg,
                    "boundary vertices turning by more than this are fixed corners, degrees")
        ->check(CLI::Range(0.0, 180.0));
    cmd->add_option("--report", a->report, "write the quality before and after and each step's figures as JSON");
    cmd->callback([a, &ctx]() {
        if (a->remesh <= 0 && !a->flips && a->odt <= 0 && a->cpt <= 0 && a->angles.empty())
            throw UsageError("optimize: nothing to do; give --remesh L, --flips, --odt N, --cpt N or --angles MIN,MAX");
        if (!a->angles.empty()) {
            refine::AngleBoundsOptions check;
            parseAngles(a->angles, check);
        }
        core::meshFormatOf(a->output);  // fail on a bad output name before any work
        std::optional<core::MetricField> metric;
        if (!a->metric.spec.empty()) {
            Stage s(ctx, "load metric " + a->metric.spec);
            metric = loadMetric(a->metric);
        }
        const core::MetricField* mp = metric ? &*metric : nullptr;
        core::TriMesh mesh;
        {
            Stage s(ctx, "read " + a->input);
            mesh = core::readMesh(a->input);
            core::validateMesh(mesh, a->input);
        }
        core::QualityOptions qo;
        qo.targetLength = a->remesh > 0 ? a->remesh : 1.0;
        const core::QualityReport before = core::measureQuality(mesh, mp, qo);
        const core::MeshCheck checkBefore = core::checkMesh(mesh);
        std::printf("%s -> %s\n", a->input.c_str(), a->output.c_str());
        printQuality("before:", before, a->remesh > 0);
        refine::HalfEdgeMesh he(mesh, a->topology);
        const nlohmann::json steps = runSteps(*a, he, mp, ctx);
        mesh = he.toTriMesh();
        const core::QualityReport after = core::measureQuality(mesh, mp, qo);
        printQuality("after:", after, a->remesh > 0);
        {
            Stage s(ctx, "write " + a->output);
            core::writeMesh(a->output, mesh);
        }
        if (!a->report.empty()) {
            const nlohmann::json j{{"input", a->input}, {"output", a->output}, {"steps", steps},
                                   {"before", qualityJson(before, checkBefore)},
                                   {"after", qualityJson(after, core::checkMesh(mesh))}};
            core::writeFileAtomically(a->report, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
        }
    });
}

}  // namespace riemesh::cli
