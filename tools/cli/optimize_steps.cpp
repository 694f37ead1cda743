#include "optimize_steps.hpp"

#include "quality_json.hpp"

#include <cstdio>
#include <sstream>

namespace riemesh::cli {

namespace {

/// Parses "MIN,MAX" into r; false when malformed.
bool parseAngles(const std::string& text, refine::AngleRange& r) {
    std::istringstream in(text);
    char comma = 0;
    return (in >> r.minDeg >> comma >> r.maxDeg) && comma == ',' && (in >> std::ws).eof();
}

nlohmann::json remeshJson(const refine::RemeshResult& r, double length, const Context& ctx) {
    std::size_t splits = 0, collapses = 0, flips = 0;
    for (const auto& round : r.rounds) splits += round.splits, collapses += round.collapses, flips += round.flips;
    print(ctx, "  remesh to L = %g: %d rounds (%s), %zu splits, %zu collapses, %zu flips\n", length, r.iterations,
          toString(r.stop), splits, collapses, flips);
    return {{"step", "remesh"}, {"targetLength", length}, {"rounds", r.iterations}, {"stop", toString(r.stop)},
            {"splits", splits}, {"collapses", collapses}, {"flips", flips}};
}

nlohmann::json flipsJson(const refine::FlipResult& v, const refine::FlipResult& d, const Context& ctx) {
    print(ctx, "  flips: %zu to equalise valences (%s), %zu to the metric Delaunay property (%s)\n", v.flips,
          toString(v.stop), d.flips, toString(d.stop));
    return {{"step", "flips"}, {"valenceFlips", v.flips}, {"delaunayFlips", d.flips}, {"stop", toString(d.stop)}};
}

nlohmann::json smoothingJson(const refine::SmoothingResult& r, refine::SmoothingMethod method, const Context& ctx) {
    const char* name = refine::toString(method);
    print(ctx, "  %s smoothing: %d sweeps (%s), energy %.6g -> %.6g, %zu moves, %zu rejected, %zu flips\n", name,
          r.iterations, toString(r.stop), r.energies.front(), r.energies.back(), r.moves, r.rejected, r.flips);
    return {{"step", name},     {"sweeps", r.iterations}, {"stop", toString(r.stop)}, {"energies", r.energies},
            {"moves", r.moves}, {"rejected", r.rejected}, {"flips", r.flips}};
}

nlohmann::json anglesJson(const refine::AngleBoundsResult& r, const refine::AngleRange& range, const Context& ctx) {
    print(ctx,
          "  angles in [%g, %g] deg: %zu -> %zu triangles outside, %d rounds (%s), %zu splits, %zu collapses, "
          "%zu flips\n",
          range.minDeg, range.maxDeg, r.badBefore, r.badAfter, r.iterations, toString(r.stop), r.splits, r.collapses,
          r.flips);
    return {{"step", "angles"},
            {"badBefore", r.badBefore},
            {"badAfter", r.badAfter},
            {"rounds", r.iterations},
            {"stop", toString(r.stop)}};
}

/// The JSON (and printed line) of one step that ran.
nlohmann::json stepJson(const refine::MeshOptimizationResult& r, const refine::MeshOptimizationOptions& o,
                        refine::OptimizationStep step, const Context& ctx) {
    switch (step) {
        case refine::OptimizationStep::Remesh:
            return remeshJson(*r.remesh, o.remeshLength, ctx);
        case refine::OptimizationStep::Flips:
            return flipsJson(*r.valenceFlips, *r.delaunayFlips, ctx);
        case refine::OptimizationStep::Smoothing:
            return smoothingJson(*r.smoothing, o.smoothing, ctx);
        case refine::OptimizationStep::Angles:
            return anglesJson(*r.angles, *o.angles, ctx);
    }
    return {};
}

/// The name a step's time is printed under with -v: remesh, flips, odt | cpt, angles.
const char* stageName(refine::OptimizationStep step, const refine::MeshOptimizationOptions& o) {
    return step == refine::OptimizationStep::Smoothing ? refine::toString(o.smoothing) : refine::toString(step);
}

}  // namespace

bool OptimizeSteps::any() const {
    return options.remeshLength > 0 || options.flips || odt > 0 || cpt > 0 || !angles.empty();
}

refine::MeshOptimizationOptions OptimizeSteps::resolve(const std::string& command) const {
    refine::MeshOptimizationOptions o = options;
    o.smoothing = cpt > 0 ? refine::SmoothingMethod::Cpt : refine::SmoothingMethod::Odt;
    o.smoothingSweeps = cpt > 0 ? cpt : odt;
    if (!angles.empty()) {
        refine::AngleRange range;
        if (!parseAngles(angles, range))
            throw UsageError(command + ": --angles must be MIN,MAX in degrees (e.g. 25,120), got '" + angles + "'");
        o.angles = range;
    }
    return o;
}

void addOptimizeOptions(CLI::App& cmd, OptimizeSteps& s) {
    const std::string group = "Optimisation steps (in this order, in the metric)";
    refine::MeshOptimizationOptions& o = s.options;
    cmd.add_option("--remesh", o.remeshLength, "split / collapse / flip / smooth to this edge length in the metric")
        ->check(CLI::PositiveNumber)
        ->group(group);
    cmd.add_option("--remesh-rounds", o.remeshRounds, "rounds of --remesh")->check(CLI::Range(1, 1000))->group(group);
    cmd.add_flag("--flips", o.flips, "flip edges to equalise valences, then to the metric Delaunay property")
        ->group(group);
    CLI::Option* odt = cmd.add_option("--odt", s.odt, "ODT smoothing sweeps (area-weighted circumcentres)")
                           ->check(CLI::Range(0, 100000))
                           ->group(group);
    CLI::Option* cpt = cmd.add_option("--cpt", s.cpt, "CPT smoothing sweeps (area-weighted centroids)")
                           ->check(CLI::Range(0, 100000))
                           ->group(group);
    odt->excludes(cpt);
    cmd.add_option("--angles", s.angles, "repair triangles with angles outside MIN,MAX degrees (in the metric)")
        ->group(group);
    cmd.add_option("--corner-angle", o.topology.cornerAngleDeg,
                   "boundary vertices turning by more than this are fixed corners, degrees")
        ->check(CLI::Range(0.0, 180.0))
        ->group(group);
}

void printQuality(const char* when, const core::QualityReport& q, bool withLengths, const Context& ctx) {
    print(ctx, "  %-7s %zu vertices, %zu triangles; q min %.4f mean %.4f; angles %.2f..%.2f deg", when, q.vertices,
          q.triangleCount, q.q.min, q.q.mean, q.minAngleDeg.min, q.maxAngleDeg.max);
    if (withLengths) print(ctx, "; edges near target %.2f %%", 100 * q.shareEdgesNearTarget);
    print(ctx, "\n");
}

nlohmann::json reportOptimization(const refine::MeshOptimizationResult& r, const refine::MeshOptimizationOptions& o,
                                  bool printLengths, const Context& ctx) {
    printQuality("before:", r.before, printLengths, ctx);
    nlohmann::json steps = nlohmann::json::array();
    for (const refine::OptimizationStepRecord& s : r.steps) {
        steps.push_back(stepJson(r, o, s.step, ctx));
        char cpu[48];
        std::snprintf(cpu, sizeof cpu, " (cpu %.3f s)", s.cpuSeconds);
        Stage::report(ctx, std::string(stageName(s.step, o)) + cpu, s.seconds);
    }
    printQuality("after:", r.after, printLengths, ctx);
    return {{"steps", steps},
            {"before", qualityJson(r.before, r.checkBefore)},
            {"after", qualityJson(r.after, r.checkAfter)}};
}

nlohmann::json optimizeAndReport(core::TriMesh& mesh, const core::MetricField* metric,
                                 const refine::MeshOptimizationOptions& options, bool printLengths,
                                 const Context& ctx) {
    const refine::MeshOptimizationResult r = refine::optimizeMesh(mesh, metric, options);
    return reportOptimization(r, options, printLengths, ctx);
}

}  // namespace riemesh::cli
