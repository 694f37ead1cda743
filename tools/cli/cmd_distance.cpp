/// \file cmd_distance.cpp
/// `riemesh distance --metric (FILE.npy | preset) --source x,y [--source x,y ...] [--mask FILE.poly]
/// [--stencil adaptive|8] -o dist.npy [--labels labels.npy] [--png dist.png] [--path x,y ...]`:
/// anisotropic fast marching (fastmarch/fast_marching.hpp) from point sources, writing the
/// distance map (H x W `<f8`, metric length units, +inf = unreachable), optionally the label
/// map (H x W `<i4`, source index, -1 = none), a picture with iso-lines, Voronoi boundaries
/// and the geodesic paths from the --path points back to their sources.

#include "command.hpp"
#include "imaging_plugin.hpp"
#include "outputs.hpp"
#include "metric_spec.hpp"

#include "riemesh/core/domain.hpp"
#include "riemesh/core/error.hpp"
#include "riemesh/core/npy.hpp"
#include "riemesh/fastmarch/fast_marching.hpp"
#include "riemesh/fastmarch/geodesic_path.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace riemesh::cli {

namespace {

struct DistanceArgs {
    MetricArgs metric;
    std::vector<std::string> sources, paths;
    std::string mask, stencil = fastmarch::toString(fastmarch::FastMarchOptions{}.stencil), output, labels, png;
    double maxDistance = std::numeric_limits<double>::infinity();
};

const char* stopName(fastmarch::StopReason r) {
    switch (r) {
        case fastmarch::StopReason::Exhausted:
            return "all reachable nodes final";
        case fastmarch::StopReason::DistanceBound:
            return "distance bound reached";
        case fastmarch::StopReason::NodeCount:
            return "node count reached";
        case fastmarch::StopReason::TargetsReached:
            return "targets reached";
    }
    return "?";
}

const char* pathStopName(fastmarch::PathStop r) {
    switch (r) {
        case fastmarch::PathStop::ReachedSource:
            return "reached its source";
        case fastmarch::PathStop::Unreachable:
            return "unreachable";
        case fastmarch::PathStop::Stalled:
            return "stalled";
        case fastmarch::PathStop::MaxSteps:
            return "step limit";
    }
    return "?";
}

// Writes every requested output, all or nothing.
void writeOutputs(const DistanceArgs& a, const fastmarch::FastMarchResult& r, const PictureWriter& picture) {
    OutputSet out;
    out.write(a.output, [&] { core::writeNpy(a.output, r.distance); });
    out.write(a.labels, [&] { core::writeNpy(a.labels, r.labels); });
    out.write(a.png, [&] { picture(a.png); });
    out.commit();
}

void runDistance(const DistanceArgs& a, const Context& ctx) {
    requireExtension("distance", a.output, ".npy", "-o");
    requireExtension("distance", a.labels, ".npy", "--labels");
    requireExtension("distance", a.png, ".png", "--png");
    requireExtension("distance", a.mask, ".poly", "--mask");
    fastmarch::FastMarchOptions opt;
    opt.stencil = fastmarch::parseStencilKind(a.stencil);  // checked at parsing (namedValue)
    opt.maxDistance = a.maxDistance;
    std::vector<fastmarch::Source> sources;
    for (const std::string& s : a.sources) sources.push_back(fastmarch::Source{parsePoint(s, "--source")});
    std::vector<core::Point2> pathStarts;
    for (const std::string& s : a.paths) pathStarts.push_back(parsePoint(s, "--path"));

    core::MetricField metric;
    {
        Stage s(ctx, "metric " + a.metric.spec);
        metric = loadMetric(a.metric);
    }
    core::Grid2<std::uint8_t> mask;
    if (!a.mask.empty()) {
        Stage s(ctx, "mask " + a.mask);
        mask = core::readPoly(a.mask).rasterize(metric.geometry());
    }
    fastmarch::FastMarchResult r;
    double seconds = 0;
    {
        Stage s(ctx, "fast marching");
        fastmarch::FastMarcher fm(metric, opt, a.mask.empty() ? nullptr : &mask);
        for (const fastmarch::Source& src : sources) fm.addSource(src);
        fm.run();
        r = fm.takeResult();
        seconds = s.seconds();
    }
    imaging::FieldOverlay overlay;
    for (const fastmarch::Source& src : r.sources) overlay.points.push_back(src.position);
    std::vector<fastmarch::GeodesicPathResult> paths;
    {
        Stage s(ctx, "geodesic paths");
        for (const core::Point2& p : pathStarts) {
            paths.push_back(fastmarch::geodesicPath(metric, r, p));
            if (paths.back().points.size() > 1) overlay.paths.push_back(paths.back().points);
        }
    }
    PictureWriter picture;
    if (!a.png.empty()) {
        Stage s(ctx, "picture");
        picture = fieldPicture(r.distance, &r.labels, overlay);
    }
    {
        Stage s(ctx, "write");
        writeOutputs(a, r, picture);
    }
    std::size_t reached = 0;
    for (double v : r.distance.data()) reached += std::isfinite(v);
    const core::GridGeometry& g = metric.geometry();
    std::printf("%s: %d x %d nodes, %zu source%s, %s stencil: %zu nodes reached, %zu accepted in %.3f s (%s) -> %s\n",
                a.metric.spec.c_str(), g.width, g.height, r.sources.size(), r.sources.size() == 1 ? "" : "s",
                a.stencil.c_str(), reached, r.accepted, seconds, stopName(r.stop), a.output.c_str());
    for (std::size_t i = 0; i < paths.size(); ++i) {
        const fastmarch::GeodesicPathResult& p = paths[i];
        std::printf("  path from (%g, %g): %s, source %d, metric length %.6g, %zu points\n", pathStarts[i].x(),
                    pathStarts[i].y(), pathStopName(p.stop), p.sourceIndex, p.length, p.points.size());
    }
}

}  // namespace

void registerDistance(CLI::App& app, const Context& ctx) {
    auto a = std::make_shared<DistanceArgs>();
    CLI::App* cmd =
        app.add_subcommand("distance", "Geodesic distance map, Voronoi labels and paths (anisotropic fast marching)");
    addMetricOptions(*cmd, a->metric);
    cmd->add_option("--source", a->sources, "source point x,y (physical coordinates); repeat for several")->required();
    cmd->add_option("--mask", a->mask, "domain .poly: nodes outside are never reached (+inf, label -1)");
    cmd->add_option("--stencil", a->stencil,
                    "adaptive (causal at any anisotropy, default) | 8 (alias eight; classic, wrong beyond ~2.4)")
        ->check(namedValue(fastmarch::parseStencilKind));
    cmd->add_option("--max-distance", a->maxDistance, "stop the front at this distance (metric length units)");
    cmd->add_option("-o,--output", a->output, "distance map, H x W .npy (float64, +inf = unreachable)")->required();
    cmd->add_option("--labels", a->labels, "label map, H x W .npy (int32 source index, -1 = none)");
    cmd->add_option("--png", a->png, "picture: colour-mapped distance, iso-lines, Voronoi boundaries, paths");
    cmd->add_option("--path", a->paths, "trace the geodesic from x,y back to its source; repeat for several");
    cmd->callback([a, &ctx]() { runDistance(*a, ctx); });
}

}  // namespace riemesh::cli
