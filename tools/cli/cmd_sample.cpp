/// \file cmd_sample.cpp
/// `riemesh sample --metric (FILE.npy | preset) [--domain FILE.poly] (-n N | --eps E) -o points.txt
/// [--mesh out.(node|msh|vtk|obj|svg)] [--png picture.png] [--cover]`: farthest point sampling
/// (refine/farthest_point_sampling.hpp) and the farthest point triangulation
/// (refine/triangulation.hpp), made valid by inserting points. points.txt lists the samples
/// (x y, physical units) after a comment header; the picture shows the distance map, the
/// Voronoi cells, the samples, the geodesic Delaunay edges and the triple points.

#include "command.hpp"
#include "imaging_plugin.hpp"
#include "outputs.hpp"
#include "metric_spec.hpp"

#include "riemesh/core/atomic_file.hpp"
#include "riemesh/core/domain.hpp"
#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_io.hpp"
#include "riemesh/fastmarch/voronoi.hpp"
#include "riemesh/refine/farthest_point_sampling.hpp"
#include "riemesh/refine/triangulation.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace riemesh::cli {

namespace {

struct SampleArgs {
    MetricArgs metric;
    std::string domain, output, mesh, png;
    std::size_t points = 0;
    double eps = std::numeric_limits<double>::quiet_NaN();  ///< NaN: not given
    bool cover = false;
};

// Samples step by step, with progress on stderr about every 10% of the points (or every
// 1000 points with --eps) for runs of 1000 points and more.
void sampleWithProgress(refine::FarthestPointSampler& s, std::size_t target) {
    s.init();
    const std::size_t every = target >= 1000 ? target / 10 : target == 0 ? 1000 : 0;
    std::size_t next = every;
    while (s.step()) {
        if (every == 0 || s.points().size() < next) continue;
        next += every;
        if (target > 0)
            std::fprintf(stderr, "riemesh: sample: %zu / %zu points, eps %.6g\n", s.points().size(), target, s.eps());
        else
            std::fprintf(stderr, "riemesh: sample: %zu points, eps %.6g\n", s.points().size(), s.eps());
    }
}

void writePoints(const std::string& path, const std::vector<core::Point2>& pts, double eps) {
    core::writeFileAtomically(path, [&](std::ostream& out) {
        out << "# riemesh sample: " << pts.size() << " points (x y, physical units); covering radius eps " << eps
            << "\n"
            << std::setprecision(17);
        for (const core::Point2& p : pts) out << p.x() << " " << p.y() << "\n";
    });
}

// The picture: distance map and cells, geodesic Delaunay edges (red), samples (markers) and
// triple points (small crosses).
PictureWriter picture(const core::MetricField& metric, const refine::FarthestPointSampler& s,
                      const refine::TriangulationResult& t) {
    const fastmarch::FastMarchResult field = s.marcher().result();
    imaging::FieldOverlay overlay;
    for (const fastmarch::GeodesicDelaunayEdge& e : fastmarch::geodesicDelaunayEdges(metric, field, t.voronoi))
        overlay.paths.push_back(e.path);
    const double h = 0.8 * metric.geometry().spacing;
    for (const fastmarch::TriplePoint& tp : t.voronoi.triples) {
        const core::Point2& p = tp.position;
        overlay.paths.push_back({p + core::Point2(-h, -h), p + core::Point2(h, h)});
        overlay.paths.push_back({p + core::Point2(-h, h), p + core::Point2(h, -h)});
    }
    overlay.points = s.points();
    imaging::FieldPictureOptions po;
    po.isoLines = 0;  // the cells are small: iso-distance lines would hide them
    return fieldPicture(field.distance, &field.labels, overlay, po);
}

void runSample(const SampleArgs& a, const Context& ctx) {
    requireExtension("sample", a.domain, ".poly", "--domain");
    requireExtension("sample", a.png, ".png", "--png");
    const bool haveEps = !std::isnan(a.eps);
    if ((a.points > 0) == haveEps) throw UsageError("sample: give exactly one of -n N and --eps E");
    if (!a.mesh.empty()) core::meshFormatOf(a.mesh);  // unknown extension: fail before the work
    core::MetricField metric;
    {
        Stage st(ctx, "metric " + a.metric.spec);
        metric = loadMetric(a.metric);
    }
    std::optional<core::Grid2<std::uint8_t>> mask;
    if (!a.domain.empty()) {
        Stage st(ctx, "domain " + a.domain);
        mask = core::readPoly(a.domain).rasterize(metric.geometry());
    }
    refine::FarthestPointOptions fo;
    fo.maxPoints = a.points;
    if (haveEps) fo.targetEps = a.eps;
    refine::TriangulationOptions to;
    to.coverRectangle = a.cover;
    if (a.cover) {
        const core::Point2 lo = metric.geometry().minCorner(), hi = metric.geometry().maxCorner();
        fo.initialPoints = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
        fo.snapToSides = 0.3;
    }
    refine::FarthestPointSampler sampler(metric, fo, mask ? &*mask : nullptr);
    Stage total(ctx, "sample total");
    double sampleSeconds = 0;
    {
        Stage st(ctx, "farthest point sampling");
        sampleWithProgress(sampler, a.points);
        sampleSeconds = st.seconds();
    }
    const std::size_t sampled = sampler.points().size();
    const double eps = sampler.eps();
    refine::TriangulationResult t;
    {
        Stage st(ctx, "triangulation");
        t = refine::triangulateSample(sampler, to);
    }
    PictureWriter pic;
    if (!a.png.empty()) {
        Stage st(ctx, "picture");
        pic = picture(metric, sampler, t);
    }
    {
        Stage st(ctx, "write");
        OutputSet out;
        out.write(a.output, [&] { writePoints(a.output, sampler.points(), sampler.eps()); });
        out.write(a.mesh, [&] { core::writeMesh(a.mesh, t.mesh); });
        out.write(a.png, [&] { pic(a.png); });
        out.commit();
    }
    std::printf(
        "%s: %zu points sampled (eps %.6g, %s) in %.3f s; %zu triangles, %s, %zu points added for validity "
        "(%d rounds, %zu flips); %.3f s in all -> %s\n",
        a.metric.spec.c_str(), sampled, eps, refine::toString(sampler.stopReason()), sampleSeconds,
        t.mesh.triangleCount(), t.valid() ? "valid" : refine::toString(t.stop), t.pointsAdded, t.rounds, t.flips,
        total.seconds(), a.output.c_str());
}

}  // namespace

void registerSample(CLI::App& app, const Context& ctx) {
    auto args = std::make_shared<SampleArgs>();
    CLI::App* cmd =
        app.add_subcommand("sample", "Farthest point sampling of a metric and the farthest point triangulation");
    addMetricOptions(*cmd, args->metric);
    cmd->add_option("--domain", args->domain, "domain .poly: sample only inside it");
    cmd->add_option("-n,--points", args->points, "number of points (initial corners included with --cover)");
    cmd->add_option("--eps", args->eps, "stop once the covering radius is at most E (metric length units, > 0)");
    cmd->add_option("-o,--output", args->output, "points file (x y per line)")->required();
    cmd->add_option("--mesh", args->mesh, "triangulation: .node/.ele, .msh, .vtk, .obj or .svg");
    cmd->add_option("--png", args->png, "picture: distance map, cells, points, geodesic Delaunay edges, triple points");
    cmd->add_flag("--cover", args->cover, "the mesh covers the whole grid rectangle (corners and sides sampled)");
    cmd->callback([args, &ctx] {
        if (!std::isnan(args->eps) && !(args->eps > 0))
            throw core::InputError("sample: --eps must be > 0 (metric length units), got " + std::to_string(args->eps));
        runSample(*args, ctx);
    });
}

}  // namespace riemesh::cli
