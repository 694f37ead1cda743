#include "riemesh/imaging/image_approximation.hpp"

#include "parallel.hpp"
#include "quality_stage.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/imaging/image_quality.hpp"
#include "riemesh/imaging/pixel_map.hpp"
#include "riemesh/imaging/planar_delaunay.hpp"
#include "riemesh/imaging/render.hpp"
#include "riemesh/refine/farthest_point_sampling.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

namespace riemesh::imaging {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void validate(const ImageValues& image, const ImageApproximationOptions& o) {
    if (image.width < 2 || image.height < 2)
        throw core::InputError("image approximation: the image must be at least 2 x 2 pixels, got " +
                               std::to_string(image.width) + " x " + std::to_string(image.height));
    if (o.vertices < 3 || o.vertices > image.pixelCount())
        throw core::InputError("image approximation: vertex budget " + std::to_string(o.vertices) +
                               " must be between 3 and the pixel count " + std::to_string(image.pixelCount()));
    if (!(o.insertFraction >= 0 && o.insertFraction < 1))
        throw core::InputError("image approximation: insertFraction must be in [0, 1)");
    if (o.samplingSpacingPx < 1) throw core::InputError("image approximation: samplingSpacingPx must be >= 1");
    if (!(o.boundarySpacingFactor > 0))
        throw core::InputError("image approximation: boundarySpacingFactor must be > 0");
    if (o.flipRounds < 0) throw core::InputError("image approximation: flipRounds must be >= 0");
}

/// Sampling grids from this many nodes on report their progress (about a second of sampling and more).
constexpr std::size_t kSamplingProgressNodes = std::size_t(1) << 20;

/// Farthest point samples: the exact boundary points first, then the FPS points; on large grids
/// `progress` hears "sampling: K of N points" at each quarter.
std::vector<core::Point2> samplePoints(const core::MetricField& metric, const std::vector<core::Point2>& boundary,
                                       std::size_t total, int spacing,
                                       const std::function<void(const std::string&)>& progress) {
    const core::GridGeometry& g = metric.geometry();
    const core::Point2 maxC = g.maxCorner();
    std::vector<core::Point2> snapped;
    std::set<std::pair<long, long>> seen;
    for (const core::Point2& p : boundary) {
        const core::Point2 q(std::min(std::round(p.x() / spacing) * spacing, maxC.x()),
                             std::min(std::round(p.y() / spacing) * spacing, maxC.y()));
        if (seen.emplace(std::lround(q.x()), std::lround(q.y())).second) snapped.push_back(q);
    }
    std::vector<core::Point2> out = boundary;
    const std::size_t extra = total > boundary.size() ? total - boundary.size() : 0;
    if (extra == 0) return out;
    refine::FarthestPointOptions fo;
    fo.initialPoints = snapped;
    fo.seedTogether = true;
    fo.maxPoints = std::min(snapped.size() + extra, g.size());
    refine::FarthestPointSampler sampler(metric, fo);
    sampler.init();
    const std::size_t quarter = progress && g.size() >= kSamplingProgressNodes ? fo.maxPoints / 4 : 0;
    for (std::size_t next = quarter; sampler.step();)
        for (; quarter > 0 && sampler.points().size() >= next && next < fo.maxPoints; next += quarter)
            progress("sampling: " + std::to_string(next) + " of " + std::to_string(fo.maxPoints) + " points");
    const std::vector<core::Point2>& points = sampler.points();
    // Samples on the last column/row of a coarse grid sit less than `spacing` px from the image's
    // right/bottom side: put them on it, so no sliver is left between them and the boundary.
    double right = 0, bottom = 0;
    for (const core::Point2& p : boundary) right = std::max(right, p.x()), bottom = std::max(bottom, p.y());
    for (auto it = points.begin() + long(snapped.size()); it != points.end(); ++it) {
        core::Point2 p = *it;
        if (p.x() >= maxC.x() - 1e-9) p.x() = right;
        if (p.y() >= maxC.y() - 1e-9) p.y() = bottom;
        out.push_back(p);
    }
    return out;
}

/// Sampling grid spacing: the requested one unless the coarse grid would be too small for the sample.
int samplingSpacing(const ImageValues& image, std::size_t sampled, int requested) {
    for (int s = requested; s > 1; --s) {
        const double nodes = double((image.width - 1) / s + 1) * double((image.height - 1) / s + 1);
        if (nodes >= 2.0 * double(sampled)) return s;
    }
    return 1;
}

void report(const ImageApproximationOptions& o, const char* stage) {
    if (o.progress) o.progress(stage);
}

/// Renders r.mesh with its vertex values at the input size; sets r.rendering, r.psnr and r.ssim.
void renderAndScore(const ImageValues& image, const PixelMap& map, ImageApproximationResult& r) {
    r.rendering = renderPiecewiseLinear8(r.mesh, map, r.mesh.attributes, image.channels, r.threads);
    const cv::Mat reference = toMat8(image, r.threads);
    r.psnr = psnr(reference, r.rendering);
    r.ssim = ssim(reference, r.rendering, r.threads);
}

}  // namespace

ImageApproximationResult approximateImage(const ImageValues& image, const ImageApproximationOptions& o) {
    validate(image, o);
    ImageApproximationResult r;
    r.channels = image.channels;
    r.threads = detail::resolveThreads(o.threads);
    const std::size_t sampled =
        std::max<std::size_t>(4, std::size_t(std::lround(double(o.vertices) * (1 - o.insertFraction))));

    report(o, "metric");
    auto t = Clock::now();
    const int s = samplingSpacing(image, sampled, o.samplingSpacingPx);
    ImageMetricOptions mo = o.metric;
    mo.budget.vertices = double(sampled);
    mo.threads = r.threads;
    mo.nodeSpacingPx = s;  // the sampling grid: the tensors only where the sampling reads them
    ImageMetricResult metric = imageMetric(image, mo);
    r.meanAnisotropy = metric.meanAnisotropy;
    if (o.keepMetric) {
        mo.nodeSpacingPx = 1;
        r.metric = imageMetric(image, mo).metric;
    }
    r.timings.metric = since(t);

    report(o, "sampling");
    t = Clock::now();
    const double spacing = o.boundarySpacingFactor * std::sqrt(double(image.pixelCount()) / double(sampled));
    std::vector<core::Point2> boundary = rectangleBoundaryPoints(image.width, image.height, spacing);
    if (boundary.size() * 2 > sampled)
        boundary = rectangleBoundaryPoints(image.width, image.height, 1e18);  // corners only
    const std::vector<core::Point2> points = samplePoints(metric.metric, boundary, sampled, s, o.progress);
    metric.metric = core::MetricField();  // not held through the improvement
    r.timings.sampling = since(t);

    report(o, "triangulation");
    t = Clock::now();
    const core::TriMesh mesh = delaunayTriangulation(points, image.width, image.height);
    r.sampledVertices = mesh.vertexCount();
    r.timings.triangulation = since(t);

    DataDependentOptions dd;
    dd.fit.method = o.fit;
    dd.flipRounds = o.flipRounds;
    dd.insertBatchFraction = o.insertBatchFraction;
    dd.relocationPasses = o.relocationPasses;
    dd.relocationStepPx = o.relocationStepPx;
    dd.threads = r.threads;
    if (o.progress) dd.progress = [&o](const std::string& step) { o.progress("improve: " + step); };
    dd.insertVertices = o.vertices > mesh.vertexCount() ? o.vertices - mesh.vertexCount() : 0;

    report(o, "improve");
    t = Clock::now();
    DataDependentResult improved = improveForImage(mesh, image, dd);
    r.insertedVertices = improved.inserted;
    r.flips = improved.flips;
    r.relocations = improved.moves;
    r.psnrBeforeImprove = 10 * std::log10(255.0 * 255.0 / std::max(improved.mseHistory.front(), 1e-12));
    if (o.quality == ImageQuality::Best) {
        report(o, "improve: exchange cycles");
        detail::QualityStageResult q = detail::bestQualityStage(image, std::move(improved), dd);
        improved = std::move(q.improved);
        r.exchangeCycles = q.cycles;
    }
    const PixelMap map = std::move(improved.map);
    r.mesh = std::move(improved.mesh);
    r.timings.improve = since(t);

    report(o, "render");
    t = Clock::now();
    renderAndScore(image, map, r);
    r.timings.render = since(t);
    return r;
}

void refitImageApproximation(const ImageValues& image, FitMethod fit, ImageApproximationResult& r) {
    const PixelMap map = rasterizeMesh(r.mesh, image.width, image.height);
    FitOptions fo;
    fo.method = fit;
    storeVertexValues(r.mesh, fitVertexValues(r.mesh, map, image, fo));
    renderAndScore(image, map, r);
}

}  // namespace riemesh::imaging
