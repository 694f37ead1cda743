#include "optimize_steps.hpp"

#include "quality_json.hpp"

#include "riemesh/refine/angle_bounds.hpp"
#include "riemesh/refine/edge_flips.hpp"
#include "riemesh/refine/remeshing.hpp"
#include "riemesh/refine/smoothing.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace riemesh::cli {

namespace {

/// Parses "MIN,MAX" into o; false when malformed.
bool parseAngles(const std::string& text, refine::AngleBoundsOptions& o) {
    std::istringstream in(text);
    char comma = 0;
    return (in >> o.minAngleDeg >> comma >> o.maxAngleDeg) && comma == ',' && (in >> std::ws).eof();
}

void printQuality(const char* when, const core::QualityReport& q, bool withLengths) {
    std::printf("  %-7s %zu vertices, %zu triangles; q min %.4f mean %.4f; angles %.2f..%.2f deg", when, q.vertices,
                q.triangleCount, q.q.min, q.q.mean, q.minAngleDeg.min, q.maxAngleDeg.max);
    if (withLengths) std::printf("; edges near target %.2f %%", 100 * q.shareEdgesNearTarget);
    std::printf("\n");
}

nlohmann::json remeshStep(const OptimizeSteps& a, refine::HalfEdgeMesh& m, const core::MetricField* metric) {
    refine::RemeshOptions o;
    o.targetLength = a.remesh;
    o.maxIterations = a.remeshRounds;
    o.topology = a.topology;
    const refine::RemeshResult r = refine::Remesher(m, metric, o).run();
    std::size_t splits = 0, collapses = 0, flips = 0;
    for (const auto& round : r.rounds) splits += round.splits, collapses += round.collapses, flips += round.flips;
    std::printf("  remesh to L = %g: %d rounds (%s), %zu splits, %zu collapses, %zu flips\n", a.remesh, r.iterations,
                toString(r.stop), splits, collapses, flips);
    return {{"step", "remesh"}, {"targetLength", a.remesh}, {"rounds", r.iterations}, {"stop", toString(r.stop)},
            {"splits", splits}, {"collapses", collapses}, {"flips", flips}};
}

nlohmann::json flipStep(refine::HalfEdgeMesh& m, const core::MetricField* metric) {
    refine::FlipOptions valence;
    valence.criterion = refine::FlipCriterion::Valence;
    const refine::FlipResult v = refine::flipEdges(m, metric, valence);
    const refine::FlipResult d = refine::flipEdges(m, metric, refine::FlipOptions{});
    std::printf("  flips: %zu to equalise valences (%s), %zu to the metric Delaunay property (%s)\n", v.flips,
                toString(v.stop), d.flips, toString(d.stop));
    return {{"step", "flips"}, {"valenceFlips", v.flips}, {"delaunayFlips", d.flips}, {"stop", toString(d.stop)}};
}

nlohmann::json smoothStep(const OptimizeSteps& a, refine::HalfEdgeMesh& m, const core::MetricField* metric) {
    refine::SmoothingOptions o;
    o.method = a.odt > 0 ? refine::SmoothingMethod::Odt : refine::SmoothingMethod::Cpt;
    o.maxIterations = a.odt > 0 ? a.odt : a.cpt;
    const refine::SmoothingResult r = refine::Smoother(m, metric, o).run();
    const char* name = a.odt > 0 ? "odt" : "cpt";
    std::printf("  %s smoothing: %d sweeps (%s), energy %.6g -> %.6g, %zu moves, %zu rejected, %zu flips\n", name,
                r.iterations, toString(r.stop), r.energies.front(), r.energies.back(), r.moves, r.rejected, r.flips);
    return {{"step", name}, {"sweeps", r.iterations}, {"stop", toString(r.stop)}, {"energies", r.energies},
            {"moves", r.moves}, {"rejected", r.rejected}, {"flips", r.flips}};
}

nlohmann::json angleStep(const OptimizeSteps& a, refine::HalfEdgeMesh& m, const core::MetricField* metric) {
    refine::AngleBoundsOptions o;
    parseAngles(a.angles, o);
    const refine::AngleBoundsResult r = refine::removeBadAngles(m, metric, o);
    std::printf("  angles in [%g, %g] deg: %zu -> %zu triangles outside, %d rounds (%s), %zu splits, %zu collapses, "
                "%zu flips\n",
                o.minAngleDeg, o.maxAngleDeg, r.badBefore, r.badAfter, r.iterations, toString(r.stop), r.splits,
                r.collapses, r.flips);
    return {{"step", "angles"}, {"badBefore", r.badBefore}, {"badAfter", r.badAfter}, {"rounds", r.iterations},
            {"stop", toString(r.stop)}};
}

}  // namespace

bool OptimizeSteps::any() const { return remesh > 0 || flips || odt > 0 || cpt > 0 || !angles.empty(); }

void OptimizeSteps::checkUsage(const std::string& command) const {
    refine::AngleBoundsOptions check;
    if (!angles.empty() && !parseAngles(angles, check))
        throw UsageError(command + ": --angles must be MIN,MAX in degrees (e.g. 25,120), got '" + angles + "'");
}

void addOptimizeOptions(CLI::App& cmd, OptimizeSteps& s) {
    const std::string group = "Optimisation steps (in this order, in the metric)";
    cmd.add_option("--remesh", s.remesh, "split / collapse / flip / smooth to this edge length in the metric")
        ->check(CLI::PositiveNumber)
        ->group(group);
    cmd.add_option("--remesh-rounds", s.remeshRounds, "rounds of --remesh")->check(CLI::Range(1, 1000))->group(group);
    cmd.add_flag("--flips", s.flips, "flip edges to equalise valences, then to the metric Delaunay property")->group(group);
    CLI::Option* odt = cmd.add_option("--odt", s.odt, "ODT smoothing sweeps (area-weighted circumcentres)")
                           ->check(CLI::Range(0, 100000))
                           ->group(group);
    CLI::Option* cpt = cmd.add_option("--cpt", s.cpt, "CPT smoothing sweeps (area-weighted centroids)")
                           ->check(CLI::Range(0, 100000))
                           ->group(group);
    odt->excludes(cpt);
    cmd.add_option("--angles", s.angles, "repair triangles with angles outside MIN,MAX degrees (in the metric)")->group(group);
    cmd.add_option("--corner-angle", s.topology.cornerAngleDeg,
                   "boundary vertices turning by more than this are fixed corners, degrees")
        ->check(CLI::Range(0.0, 180.0))
        ->group(group);
}

nlohmann::json runOptimizeSteps(const OptimizeSteps& a, refine::HalfEdgeMesh& m, const core::MetricField* metric,
                                const Context& ctx) {
    nlohmann::json steps = nlohmann::json::array();
    if (a.remesh > 0) {
        Stage s(ctx, "remesh");
        steps.push_back(remeshStep(a, m, metric));
    }
    if (a.flips) {
        Stage s(ctx, "flips");
        steps.push_back(flipStep(m, metric));
    }
    if (a.odt > 0 || a.cpt > 0) {
        Stage s(ctx, a.odt > 0 ? "odt" : "cpt");
        steps.push_back(smoothStep(a, m, metric));
    }
    if (!a.angles.empty()) {
        Stage s(ctx, "angles");
        steps.push_back(angleStep(a, m, metric));
    }
    return steps;
}

nlohmann::json OptimizeOutcome::json() const {
    return {{"steps", steps}, {"before", qualityJson(before, checkBefore)}, {"after", qualityJson(after, checkAfter)}};
}

OptimizeOutcome optimizeMesh(const OptimizeSteps& steps, core::TriMesh& mesh, const OptimizeSetting& setting,
                             const Context& ctx) {
    OptimizeOutcome out;
    out.before = core::measureQuality(mesh, setting.metric, setting.quality);
    out.checkBefore = core::checkMesh(mesh);
    printQuality("before:", out.before, setting.printLengths);
    refine::TopologyOptions topology = steps.topology;
    topology.fixedVertices = setting.fixedVertices;
    refine::HalfEdgeMesh he(mesh, topology);
    out.steps = runOptimizeSteps(steps, he, setting.metric, ctx);
    mesh = he.toTriMesh();
    out.after = core::measureQuality(mesh, setting.metric, setting.quality);
    out.checkAfter = core::checkMesh(mesh);
    printQuality("after:", out.after, setting.printLengths);
    if (!out.checkAfter.ok())
        throw std::runtime_error("the optimised mesh is invalid: " + out.checkAfter.summary());
    return out;
}

}  // namespace riemesh::cli
