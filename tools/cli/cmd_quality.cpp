/// \file cmd_quality.cpp
/// `riemesh quality MESH [--metric ...] [--target L] [--report r.json] [--png hist.png]`:
/// quality of a mesh in a metric (core/mesh_quality.hpp) as text, JSON and histograms, and a
/// diagnosis of broken meshes (core::checkMesh): problems are reported, not hidden.
///
/// The mesh is read without validation (core::MeshReadOptions), so inverted, degenerate and
/// repeated-corner triangles, corners out of range, non-manifold edges and unreferenced vertices
/// are all counted and listed (text, and "problems" in the JSON report), and the measurable part
/// is measured (core::measureQuality skips triangles with bad corners). Exit status: 0 for a
/// valid mesh, 3 for an invalid one (the report and histograms are still written), 1 when the
/// file cannot be read (bad syntax), 2 for a usage error.

#include "command.hpp"
#include "imaging_plugin.hpp"
#include "metric_spec.hpp"
#include "outputs.hpp"
#include "quality_json.hpp"

#include "riemesh/core/atomic_file.hpp"
#include "riemesh/core/mesh_io.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

namespace riemesh::cli {

namespace {

constexpr int kInvalidMesh = 3;  ///< exit status when the mesh is invalid (the report is still written)

struct QualityArgs {
    std::string input, report, png;
    MetricArgs metric;
    core::QualityOptions quality;
};

void printDistribution(const char* name, const core::Distribution& d) {
    std::printf("  %-18s min %-9.4g p05 %-9.4g mean %-9.4g p50 %-9.4g p95 %-9.4g max %.4g\n", name, d.min, d.p05,
                d.mean, d.p50, d.p95, d.max);
}

/// "    2 inverted (clockwise) triangle(s): 0 3", one line per problem kind present (MeshCheck::summary).
void printProblems(const core::MeshCheck& check) {
    std::istringstream lines(check.summary());
    for (std::string line; std::getline(lines, line);) std::printf("    %s\n", line.c_str());
}

void printReport(const std::string& path, const core::QualityReport& q, const core::MeshCheck& check,
                 const std::string& metricName, double target) {
    std::printf("%s: %zu vertices, %zu triangles, %zu edges (metric %s, target edge length %g)\n", path.c_str(),
                q.vertices, q.triangleCount, q.edges, metricName.c_str(), target);
    if (check.ok()) {
        std::printf("  valid mesh:        yes\n");
    } else {
        std::printf("  valid mesh:        NO (triangle and vertex indices from 0, in file order)\n");
        printProblems(check);
        std::printf("  measured:          %zu of %zu triangles", q.measuredTriangles, q.triangleCount);
        if (q.skippedTriangles) std::printf("; %zu skipped (a corner out of range or repeated)", q.skippedTriangles);
        if (check.inverted) std::printf("; inverted ones count with q < 0");
        std::printf("\n");
    }
    if (q.measuredTriangles == 0) return;
    printDistribution("q", q.q);
    printDistribution("min angle (deg)", q.minAngleDeg);
    printDistribution("max angle (deg)", q.maxAngleDeg);
    printDistribution("radius / edge", q.radiusEdge);
    printDistribution("edge length", q.edgeLength);
    printDistribution("interior valence", q.valence);
    std::printf("  edges in [L/sqrt2, L sqrt2]: %.2f %%\n", 100 * q.shareEdgesNearTarget);
}

void writeReport(const QualityArgs& a, const core::QualityReport& q, const core::MeshCheck& check,
                 const std::string& metricName) {
    nlohmann::json j = qualityJson(q, check);
    j["mesh"] = a.input;
    j["metric"] = metricName;
    j["targetLength"] = a.quality.targetLength;
    j["problems"] = problemsJson(check);
    core::writeFileAtomically(a.report, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
    std::printf("  report:            %s\n", a.report.c_str());
}

void drawHistograms(const QualityArgs& a, const core::QualityReport& q, const std::string& metricName) {
    imaging::QualityPictureOptions po;
    po.targetLength = a.quality.targetLength;
    po.title = a.input + " (metric " + metricName + ")";
    qualityPicture(q, po)(a.png);
    std::printf("  histograms:        %s\n", a.png.c_str());
}

}  // namespace

void registerQuality(CLI::App& app, const Context& ctx) {
    auto a = std::make_shared<QualityArgs>();
    CLI::App* cmd = app.add_subcommand(
        "quality", "Measure a mesh in a metric (angles, q, edge lengths, valence) and diagnose problems");
    cmd->add_option("mesh", a->input, "mesh (NAME.node / NAME.ele or .msh)")->required();
    addMetricOptions(*cmd, a->metric, false);
    cmd->add_option("--target", a->quality.targetLength, "target edge length L in the metric (metric length units)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--report", a->report, "write the report as JSON");
    cmd->add_option("--png", a->png, "draw the histograms (PNG)");
    cmd->add_option("--bins", a->quality.histogramBins, "histogram bins")->check(CLI::Range(1, 1000));
    cmd->add_option("--edge-samples", a->quality.edgeSamples, "pieces per edge for integrated metric lengths")
        ->check(CLI::Range(1, 1000));
    cmd->footer(
        "An invalid mesh (inverted, degenerate or repeated-corner triangles, corners out of range, non-manifold\n"
        "edges, unreferenced vertices) is diagnosed: every kind is counted and its first triangles / vertices\n"
        "listed (indices from 0), and the rest is measured. Exit status: 0 valid mesh, 3 invalid mesh (report\n"
        "and histograms still written), 1 unreadable file, 2 usage error.");
    cmd->callback([a, &ctx]() {
        if (!a->png.empty() && std::filesystem::path(a->png).extension() != ".png")
            throw UsageError("quality: --png must name a .png file, got '" + a->png + "'");
        std::optional<core::MetricField> metric;
        if (!a->metric.spec.empty()) {
            Stage s(ctx, "load metric " + a->metric.spec);
            metric = loadMetric(a->metric);
        }
        core::TriMesh mesh;
        {
            Stage s(ctx, "read " + a->input);
            mesh = core::readMesh(a->input, {.validate = false});
        }
        const core::MeshCheck check = core::checkMesh(mesh);
        core::QualityReport q;
        {
            Stage s(ctx, "measure");
            q = core::measureQuality(mesh, metric ? &*metric : nullptr, a->quality);
        }
        const std::string metricName = a->metric.spec.empty() ? "euclidean" : a->metric.spec;
        printReport(a->input, q, check, metricName, a->quality.targetLength);
        OutputSet outputs;  // report and picture, all or nothing
        outputs.write(a->report, [&] {
            Stage s(ctx, "write " + a->report);
            writeReport(*a, q, check, metricName);
        });
        outputs.write(a->png, [&] {
            Stage s(ctx, "draw " + a->png);
            drawHistograms(*a, q, metricName);
        });
        outputs.commit();
        if (!check.ok()) throw ExitStatus(kInvalidMesh, a->input + ": invalid mesh (problems listed above)");
    });
}

}  // namespace riemesh::cli
