/// \file cmd_domain.cpp
/// `riemesh domain IN.poly [--metric FILE.npy|preset] [--size U] [--max-ratio R | --min-angle D]
/// [--lloyd N] [--remesh L] [--flips] [--odt N | --cpt N] [--angles MIN,MAX]
/// -o OUT.(node|ele|msh|vtk|obj|svg) [--png picture.png] [--report report.json]`:
/// quality meshing of a planar domain by anisotropic Delaunay refinement on a fast-marching
/// canvas, optionally followed by geodesic Lloyd and the optimisation steps with the refinement
/// bound re-imposed, all in refine::meshDomain (refine/domain_mesher.hpp: the domain's input
/// vertices and the small-angle protection stay fixed, the other boundary vertices slide along
/// their segment). This file parses, fills DomainMeshOptions, prints and writes. Several inputs
/// (or --jobs / --shard / --skip-existing) make a batch (batch.hpp) with {stem} in the output names.

#include "batch.hpp"
#include "command.hpp"
#include "imaging_plugin.hpp"
#include "metric_spec.hpp"
#include "optimize_steps.hpp"
#include "outputs.hpp"
#include "quality_json.hpp"

#include "riemesh/core/atomic_file.hpp"
#include "riemesh/core/domain.hpp"
#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_io.hpp"
#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/fastmarch/fast_marching.hpp"
#include "riemesh/refine/conforming_triangulation.hpp"
#include "riemesh/refine/domain_mesher.hpp"

#include <nlohmann/json.hpp>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace riemesh::cli {

namespace {

struct DomainArgs {
    std::vector<std::string> inputs;  ///< as given
    std::string input;                ///< the file being processed
    std::string output, png, report, outdir;
    MetricArgs metric;
    std::optional<double> size, maxRatio, minAngle;
    int lloyd = 0;
    double canvasSpacing = 0;
    std::size_t maxPoints = refine::DomainMeshOptions{}.maxPoints;
    std::vector<std::string> regionSizes;  ///< "ATTRIBUTE=SIZE"
    OptimizeSteps steps;
    BatchOptions batch;
};

/// Parses --region-size values "ATTRIBUTE=SIZE".
std::vector<std::pair<double, double>> regionSizes(const std::vector<std::string>& specs) {
    std::vector<std::pair<double, double>> out;
    for (const std::string& s : specs) {
        const auto eq = s.find('=');
        std::size_t n1 = 0, n2 = 0;
        double attribute = 0, size = 0;
        try {
            if (eq == std::string::npos) throw std::invalid_argument("no =");
            attribute = std::stod(s.substr(0, eq), &n1);
            size = std::stod(s.substr(eq + 1), &n2);
        } catch (const std::exception&) {
            n1 = 0;
        }
        if (n1 == 0 || n1 != eq || n2 != s.size() - eq - 1)
            throw UsageError("--region-size: expected ATTRIBUTE=SIZE (two numbers), got '" + s + "'");
        out.push_back({attribute, size});
    }
    return out;
}

double peakMemoryMB() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_maxrss) / 1024.0;
}

refine::DomainMeshOptions meshOptions(const DomainArgs& a) {
    if (a.maxRatio && a.minAngle) throw UsageError("give either --max-ratio or --min-angle, not both");
    refine::DomainMeshOptions o;
    if (a.size) {
        if (!(*a.size > 0)) throw core::InputError("--size must be positive, got " + std::to_string(*a.size));
        o.targetEdge = *a.size;
    }
    if (a.minAngle) {
        if (!(*a.minAngle > 0))
            throw core::InputError("--min-angle must be positive, got " + std::to_string(*a.minAngle));
        o.minAngleDeg = *a.minAngle;
    }
    if (a.maxRatio) {
        const double lo = refine::radiusEdgeForMinAngle(refine::kMaxMinAngleDeg);
        if (!(*a.maxRatio >= lo))
            throw core::InputError("--max-ratio " + std::to_string(*a.maxRatio) + " cannot be reached: refinement " +
                                   "terminates only for ratios >= " + std::to_string(lo) + " (min angle 34 degrees)");
        o.maxRadiusEdge = *a.maxRatio;
    }
    o.lloydIterations = a.lloyd;
    o.regionSizes = regionSizes(a.regionSizes);
    o.maxPoints = a.maxPoints;
    o.canvas.spacing = a.canvasSpacing;
    return o;
}

/// Number of constrained edges of each marker, keyed by the marker as text.
nlohmann::json edgesPerMarker(const core::TriMesh& mesh) {
    std::map<int, std::size_t> n;
    for (const core::ConstrainedEdge& e : mesh.edges) ++n[e.marker];
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [marker, count] : n) j[std::to_string(marker)] = count;
    return j;
}

nlohmann::json reportJson(const refine::DomainMeshResult& r, const core::QualityReport& qe,
                          const core::QualityReport& qm, const core::MeshCheck& check, double seconds) {
    std::size_t exempt = 0;
    for (char c : r.nearSmallAngle) exempt += c != 0;
    const auto& g = r.canvas;
    return {{"vertices", r.mesh.vertices.size()},
            {"triangles", r.mesh.triangles.size()},
            {"boundaryEdges", r.mesh.edges.size()},
            {"edgesPerMarker", edgesPerMarker(r.mesh)},
            {"trianglesNearSmallAngles", exempt},
            {"stop", refine::toString(r.stop)},
            {"bounds",
             {{"maxRadiusEdge", r.maxRadiusEdge},
              {"maxCircumradius",
               std::isfinite(r.maxCircumradius) ? nlohmann::json(r.maxCircumradius) : nlohmann::json(nullptr)}}},
            {"canvas", {{"width", g.width}, {"height", g.height}, {"spacing", g.spacing}, {"bytes", r.canvasBytes}}},
            {"refinement",
             {{"rounds", r.refinement.rounds},
              {"boundarySplits", r.refinement.boundarySplits},
              {"triplePoints", r.refinement.triplePoints},
              {"staleSkips", r.refinement.staleSkips},
              {"canvasTouched", r.refinement.canvasTouched}}},
            {"lloyd",
             {{"iterations", r.lloyd.iterations},
              {"energy", r.lloyd.energy},
              {"stepLength", r.lloyd.stepLength},
              {"canvas",
               {{"width", r.lloydCanvas.width}, {"height", r.lloydCanvas.height}, {"spacing", r.lloydCanvas.spacing}}},
              {"stop", refine::toString(r.lloyd.stop)},
              {"remarchedNodes", r.lloyd.remarchedNodes},
              {"coarse",
               {{"iterations", r.lloydCoarse.iterations},
                {"energy", r.lloydCoarse.energy},
                {"canvas", {{"width", g.width}, {"height", g.height}, {"spacing", g.spacing}}}}},
              {"pointsAddedAfter", r.rerefinement.triplePoints + r.rerefinement.boundarySplits}}},
            {"euclidean", qualityJson(qe, check)},
            {"metric", qualityJson(qm, check)},
            {"seconds",
             {{"canvas", r.seconds.canvas},
              {"refine", r.seconds.refine},
              {"lloyd", r.seconds.lloyd},
              {"refineAfterLloyd", r.seconds.rerefine},
              {"steps", r.seconds.steps},
              {"mesher", r.seconds.total},
              {"total", seconds}}},
            {"peakMemoryMB", peakMemoryMB()}};
}

void writePicture(const std::string& path, const core::Domain& d, const core::MetricField* metric,
                  const refine::DomainMeshResult& r) {
    refine::CanvasOptions co;  // the mesher's canvas, refined to about 700 nodes along the longer side
    const core::Box2 box = d.bounds();
    co.spacing = std::min(r.canvas.spacing, std::max(box.max.x() - box.min.x(), box.max.y() - box.min.y()) / 700);
    const refine::DomainCanvas cv = refine::makeDomainCanvas(d, metric, co);
    std::vector<fastmarch::Source> src;
    for (const auto& p : r.mesh.vertices) src.push_back(fastmarch::Source{p});
    const fastmarch::FastMarchResult f = fastmarch::fastMarch(cv.metric, src, {}, &cv.mask);
    imaging::FieldOverlay overlay;
    for (const auto& t : r.mesh.triangles)
        for (int k = 0; k < 3; ++k)
            if (t[k] < t[(k + 1) % 3])
                overlay.paths.push_back({r.mesh.vertices[t[k]], r.mesh.vertices[t[(k + 1) % 3]]});
    imaging::FieldPictureOptions po;
    po.isoLines = 0;
    po.yUp = true;  // a domain's +y points up, as in the SVG output
    fieldPicture(f.distance, &f.labels, overlay, po)(path);
}

/// Prints what the optimisation steps and the bound's repair did; returns the report's
/// "optimize" object ({"steps", "before", "after"[, "repair"], "bound"}).
nlohmann::json reportDomainSteps(const DomainArgs& a, const refine::DomainMeshOptions& o,
                                 const refine::DomainMeshResult& r, const Context& ctx) {
    const bool lengths = a.size.has_value();
    print(ctx, "optimising the mesh of %s:\n", a.input.c_str());
    nlohmann::json j = reportOptimization(*r.optimization, o.steps, lengths, ctx);
    nlohmann::json bound{{"maxRadiusEdge", r.maxRadiusEdge}, {"trianglesAboveAfterSteps", r.trianglesAboveAfterSteps}};
    if (r.repair) {
        print(ctx, "  %zu triangles above the radius-edge bound %.4g (min angle %.2f deg): repairing\n",
              r.trianglesAboveAfterSteps, r.maxRadiusEdge, r.repairAngles.minDeg);
        refine::MeshOptimizationOptions repair;
        repair.angles = r.repairAngles;
        j["repair"] = reportOptimization(*r.repair, repair, lengths, ctx);
    }
    bound["trianglesAboveAtEnd"] = r.trianglesAboveAtEnd;
    if (r.trianglesAboveAtEnd != 0)
        print(ctx, "  warning: %zu triangles stay above the bound\n", r.trianglesAboveAtEnd);
    j["bound"] = bound;
    return j;
}

/// The arguments with the defaults that depend on other arguments: a metric without --size
/// means its unit mesh (--size 1), the convention of BAMG, MMG and gmsh's metric fields.
DomainArgs withDefaults(const DomainArgs& given) {
    DomainArgs a = given;
    if (!a.size && !a.metric.spec.empty()) a.size = 1.0;
    return a;
}

void run(const DomainArgs& given, const Context& ctx) {
    const DomainArgs a = withDefaults(given);
    const auto start = std::chrono::steady_clock::now();
    requireInputFile(a.input, "a .poly file");
    refine::DomainMeshOptions o = meshOptions(a);
    o.steps = a.steps.resolve("domain");
    core::meshFormatOf(a.output);  // refuse a bad extension before the work
    requireExtension("domain", a.png, ".png", "--png");
    core::Domain d;
    {
        Stage s(ctx, "read " + a.input);
        d = core::readPoly(a.input);
    }
    std::optional<core::MetricField> metric;
    if (!a.metric.spec.empty()) {
        Stage s(ctx, "metric");
        metric = loadMetric(a.metric);
    }
    // Progress on stderr once a run has taken a second, then at most once a second; a batch
    // prints one line per file instead.
    if (!ctx.transcript)
        o.progress = [next = 1.0](const refine::DomainMeshProgress& p) mutable {
            if (p.seconds < next) return;
            next = p.seconds + 1;
            std::fprintf(stderr, "riemesh: %s: round %d, %zu points, %zu triangles, %.1f s\n", p.stage.c_str(), p.round,
                         p.points, p.triangles, p.seconds);
        };
    refine::DomainMeshResult r;
    {
        Stage s(ctx, "mesh");
        r = refine::meshDomain(d, metric ? &*metric : nullptr, o);
    }
    const core::MeshCheck check = core::checkMesh(r.mesh);
    if (!check.ok()) throw std::runtime_error("internal error: the mesh is invalid: " + check.summary());
    core::QualityOptions qo;
    qo.targetLength = o.targetEdge > 0 ? o.targetEdge : 1.0;
    nlohmann::json optimized;
    if (r.optimization) optimized = reportDomainSteps(a, o, r, ctx);
    const core::QualityReport qe = core::measureQuality(r.mesh, nullptr, qo);
    const core::QualityReport qm = metric ? core::measureQuality(r.mesh, &*metric, qo) : qe;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    nlohmann::json rep = reportJson(r, qe, qm, check, seconds);
    if (!optimized.is_null()) rep["optimize"] = optimized;
    if (!a.size) {  // no target length: the edge-length share would be measured against an arbitrary 1
        rep["euclidean"]["shareEdgesNearTarget"] = nullptr;
        rep["metric"]["shareEdgesNearTarget"] = nullptr;
    }
    OutputSet outputs;
    outputs.write(a.output, [&] {
        Stage s(ctx, "write " + a.output);
        core::writeMesh(a.output, r.mesh);
    });
    outputs.write(a.png, [&] {
        Stage s(ctx, "picture " + a.png);
        writePicture(a.png, d, metric ? &*metric : nullptr, r);
    });
    outputs.write(a.report,
                  [&] { core::writeFileAtomically(a.report, [&](std::ostream& out) { out << rep.dump(2) << "\n"; }); });
    outputs.commit();
    print(ctx, "%s: %zu vertices, %zu triangles, min angle %.2f deg (metric %.2f), max radius-edge %.3f (metric), ",
          a.output.c_str(), r.mesh.vertices.size(), r.mesh.triangles.size(), qe.minAngleDeg.min, qm.minAngleDeg.min,
          qm.radiusEdge.max);
    if (a.size) print(ctx, "%.1f%% metric edges in [L/sqrt2, L sqrt2], ", 100 * qm.shareEdgesNearTarget);
    print(ctx, "%.2f s, peak %.0f MB\n", seconds, peakMemoryMB());
    std::string markers;
    for (const auto& [marker, count] : rep["edgesPerMarker"].items())
        markers += (markers.empty() ? "" : ", ") + std::string("marker ") + marker + ": " +
                   std::to_string(count.get<std::size_t>());
    print(ctx, "  constrained edges: %zu (%s)\n", r.mesh.edges.size(), markers.c_str());
}

/// One file of the call: its input, {stem} expanded in the output names, relative names in --outdir.
DomainArgs forFile(const DomainArgs& all, const std::string& input) {
    DomainArgs a = all;
    a.input = input;
    for (std::string* name : {&a.output, &a.png, &a.report}) {
        *name = expandStem(*name, input);
        if (!name->empty() && !a.outdir.empty() && std::filesystem::path(*name).is_relative())
            *name = (std::filesystem::path(a.outdir) / *name).string();
    }
    return a;
}

/// Every file the run of `a` writes (a Triangle mesh as NAME.node and NAME.ele).
std::vector<std::string> outputsOf(const DomainArgs& a) {
    core::meshFormatOf(a.output);  // refuse a bad extension before the work
    requireExtension("domain", a.png, ".png", "--png");
    std::vector<std::string> out = filesWrittenTo(a.output);
    for (const std::string& extra : {a.png, a.report})
        if (!extra.empty()) out.push_back(extra);
    return out;
}

/// Several inputs: the batch of run.
void runDomains(const DomainArgs& a, const Context& ctx) {
    BatchJob job;
    job.command = "domain";
    job.inputs = a.inputs;
    job.outdir = a.outdir;
    job.fileOptions = {{"-o", a.output}, {"--png", a.png}, {"--report", a.report}};
    job.outputs = [&a](const std::string& input) { return outputsOf(forFile(a, input)); };
    job.run = [&a](const std::string& input, const Context& c) { run(forFile(a, input), c); };
    runBatch(job, a.batch, ctx);
}

}  // namespace

void registerDomain(CLI::App& app, const Context& ctx) {
    auto a = std::make_shared<DomainArgs>();
    CLI::App* cmd = app.add_subcommand(
        "domain",
        "Mesh a .poly domain by anisotropic Delaunay refinement (+ geodesic Lloyd on a fast-marching canvas)");
    cmd->add_option("input", a->inputs, "domain files (.poly); several make a batch")->required();
    cmd->add_option("-o,--output", a->output,
                    "output mesh (.node/.ele, .msh, .vtk, .obj, .svg; {stem} = the input's stem)")
        ->required();
    addMetricOptions(*cmd, a->metric, false);
    cmd->add_option("--size", a->size,
                    "target edge length in metric units (default with --metric: 1, the metric's unit mesh; without a "
                    "metric: no size bound)");
    cmd->add_option("--max-ratio", a->maxRatio, "largest circumradius / shortest edge in the metric (default 1.414)");
    cmd->add_option("--min-angle", a->minAngle, "smallest angle in degrees (<= 34; rho = 1 / (2 sin angle))");
    cmd->add_option("--lloyd", a->lloyd, "geodesic Lloyd iterations after refinement")->check(CLI::Range(0, 10000));
    cmd->add_option("--canvas-spacing", a->canvasSpacing,
                    "canvas node spacing of geodesic Lloyd (physical units; default automatic)");
    cmd->add_option("--max-points", a->maxPoints,
                    "point budget (default 20000000): a size whose estimated point count exceeds it is refused at "
                    "once, and refinement stops with an error when it reaches it");
    cmd->add_option("--region-size", a->regionSizes,
                    "ATTRIBUTE=SIZE: target edge length in the regions with that attribute (repeatable); a "
                    "region's max area in the .poly applies too");
    cmd->add_option("--outdir", a->outdir, "directory for relative output names (default: the current directory)");
    cmd->add_option("--png", a->png, "picture, +y up: canvas Voronoi cells of the mesh vertices with the mesh edges");
    addOptimizeOptions(*cmd, a->steps);
    cmd->add_option("--report", a->report,
                    "JSON report (counts, angles, ratios, edge lengths, timings, memory; optimisation steps)");
    addBatchOptions(*cmd, a->batch);
    cmd->footer(
        "The bounds hold for every triangle not next to an input angle below 60 degrees, in the metric at\n"
        "its centroid as the canvas samples it (within about 1% in the input metric). Optimisation steps\n"
        "raise mean quality; triangles they push above the radius-edge bound are then repaired (angle\n"
        "repair at the bound's angle) and any left are reported (report: optimize.bound).\n"
        "Anisotropic unit mesh recipe: --size 1 --remesh 1 --flips --odt 10 --angles 35,110\n"
        "(the library's refine::unitMeshRecipe; Python: mesh_domain(domain, metric)).\n"
        "Batch: riemesh domain a.poly b.poly ... -o '{stem}.msh' [--outdir D] [--jobs N] [--shard K/N]\n"
        "[--skip-existing] runs every file as a single call would (the same outputs, bit for bit), N at a\n"
        "time; one line per file, a summary, exit status 1 when any file failed (each failure: one line\n"
        "on stderr, no output of that file). With several inputs, -o, --png and --report must contain\n"
        "{stem}; two inputs writing the same file are refused. No progress lines inside a file.");
    cmd->callback([a, &ctx]() {
        a->steps.resolve("domain");  // a malformed --angles fails before the work
        if (isBatch(a->inputs.size(), a->batch))
            runDomains(*a, ctx);
        else
            run(forFile(*a, a->inputs.front()), ctx);
    });
}

}  // namespace riemesh::cli
