/// \file cmd_quality.cpp
/// `riemesh quality MESH [--metric ...] [--target L] [--report r.json] [--png hist.png]`:
/// quality of a mesh in a metric (core/mesh_quality.hpp) as text, JSON and histograms, and a
/// diagnosis of broken meshes (core::checkMesh): problems are reported, not hidden.

#include "command.hpp"
#include "metric_spec.hpp"
#include "quality_json.hpp"

#include "riemesh/core/atomic_file.hpp"
#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_io.hpp"
#include "riemesh/imaging/image_io.hpp"
#include "riemesh/imaging/quality_picture.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace riemesh::cli {

namespace {

struct QualityArgs {
    std::string input, report, png;
    MetricArgs metric;
    core::QualityOptions quality;
};

void printDistribution(const char* name, const core::Distribution& d) {
    std::printf("  %-18s min %-9.4g p05 %-9.4g mean %-9.4g p50 %-9.4g p95 %-9.4g max %.4g\n", name, d.min, d.p05, d.mean,
                d.p50, d.p95, d.max);
}

void printReport(const std::string& path, const core::QualityReport& q, const core::MeshCheck& check,
                 const std::string& metricName, double target) {
    std::printf("%s: %zu vertices, %zu triangles, %zu edges (metric %s, target edge length %g)\n", path.c_str(),
                q.vertices, q.triangleCount, q.edges, metricName.c_str(), target);
    if (check.ok()) {
        std::printf("  valid mesh:        yes\n");
    } else {
        std::string s = check.summary();
        for (std::size_t i = 0; (i = s.find('\n', i)) != std::string::npos && i + 1 < s.size();) s.replace(i, 1, "\n                     ");
        std::printf("  valid mesh:        NO\n                     %s", s.c_str());
    }
    printDistribution("q", q.q);
    printDistribution("min angle (deg)", q.minAngleDeg);
    printDistribution("max angle (deg)", q.maxAngleDeg);
    printDistribution("radius / edge", q.radiusEdge);
    printDistribution("edge length", q.edgeLength);
    printDistribution("interior valence", q.valence);
    std::printf("  edges in [L/sqrt2, L sqrt2]: %.2f %%\n", 100 * q.shareEdgesNearTarget);
}

/// Reads the mesh; a mesh the reader rejects as invalid is reported (text and JSON) before
/// the error is passed on, so the command doubles as a diagnosis tool.
core::TriMesh readForDiagnosis(const QualityArgs& a) {
    try {
        return core::readMesh(a.input);
    } catch (const core::InputError& e) {
        const std::string what = e.what();
        if (what.find("invalid mesh") == std::string::npos) throw;
        std::printf("%s: cannot be measured\n  valid mesh:        NO\n  problems:          %s\n", a.input.c_str(),
                    what.c_str());
        if (!a.report.empty())
            core::writeFileAtomically(a.report, [&](std::ostream& out) {
                out << nlohmann::json{{"mesh", a.input}, {"valid", false}, {"problems", what}}.dump(2) << "\n";
            });
        throw;
    }
}

}  // namespace

void registerQuality(CLI::App& app, const Context& ctx) {
    auto a = std::make_shared<QualityArgs>();
    CLI::App* cmd = app.add_subcommand("quality", "Measure a mesh in a metric (angles, q, edge lengths, valence) and diagnose problems");
    cmd->add_option("mesh", a->input, "mesh (NAME.node / NAME.ele or .msh)")->required();
    addMetricOptions(*cmd, a->metric, false);
    cmd->add_option("--target", a->quality.targetLength, "target edge length L in the metric (metric length units)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--report", a->report, "write the report as JSON");
    cmd->add_option("--png", a->png, "draw the histograms (PNG)");
    cmd->add_option("--bins", a->quality.histogramBins, "histogram bins")->check(CLI::Range(1, 1000));
    cmd->add_option("--edge-samples", a->quality.edgeSamples, "pieces per edge for integrated metric lengths")
        ->check(CLI::Range(1, 1000));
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
            mesh = readForDiagnosis(*a);
        }
        const core::MeshCheck check = core::checkMesh(mesh);
        core::QualityReport q;
        {
            Stage s(ctx, "measure");
            q = core::measureQuality(mesh, metric ? &*metric : nullptr, a->quality);
        }
        const std::string metricName = a->metric.spec.empty() ? "euclidean" : a->metric.spec;
        printReport(a->input, q, check, metricName, a->quality.targetLength);
        if (!a->report.empty()) {
            Stage s(ctx, "write " + a->report);
            nlohmann::json j = qualityJson(q, check);
            j["mesh"] = a->input;
            j["metric"] = metricName;
            j["targetLength"] = a->quality.targetLength;
            core::writeFileAtomically(a->report, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
            std::printf("  report:            %s\n", a->report.c_str());
        }
        if (!a->png.empty()) {
            Stage s(ctx, "draw " + a->png);
            imaging::QualityPictureOptions po;
            po.targetLength = a->quality.targetLength;
            po.title = a->input + " (metric " + metricName + ")";
            imaging::writeImage(a->png, imaging::renderQualityHistograms(q, po));
            std::printf("  histograms:        %s\n", a->png.c_str());
        }
    });
}

}  // namespace riemesh::cli
