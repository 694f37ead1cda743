#pragma once
/// \file image_approximation.hpp
/// The image-to-triangulation pipeline (docs/design.md 2.6):
/// image -> metric (image_metric.hpp) scaled to the sampling budget -> farthest point sampling
/// with the fast-marching kernel, started from points on the rectangle's boundary (corners
/// included, so the mesh covers every pixel centre) -> triangulation of the samples ->
/// vertex values (least squares or interpolation) -> data-dependent improvement
/// (error-driven insertion of the rest of the budget, L2-reducing flips; data_dependent.hpp)
/// -> rendering at the input size, PSNR and SSIM.
///
/// The sampling can run on a coarser copy of the pixel grid (`samplingSpacingPx` > 1: the metric
/// taken every s-th pixel, tensors unchanged since they are in pixel units); the samples then sit
/// on those nodes, the boundary points keep their exact positions on the rectangle.

#include "riemesh/core/trimesh.hpp"
#include "riemesh/imaging/approximation.hpp"
#include "riemesh/imaging/data_dependent.hpp"
#include "riemesh/imaging/image_metric.hpp"
#include "riemesh/imaging/image_values.hpp"

#include <opencv2/core.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace riemesh::imaging {

/// How hard the pipeline works for the error. Best adds exchange cycles after the improvement
/// (docs/image_quality.md): the budget's vertices plus as many again inserted by the error-driven
/// insertion (with flips and relocation), then the vertices whose removal adds the least squared
/// error of the fitted function removed again down to the budget (decremental steps, the star's
/// hole re-triangulated, the values refitted between batches), then flips and relocation; a cycle
/// is kept only when it lowers the error (so Best is never worse than Fast), the following
/// cycles exchange a quarter of the budget.
enum class ImageQuality {
    Fast,  ///< the pipeline as described above (the default)
    Best,  ///< then exchange cycles: insertion and decremental steps on the improved mesh (the pipeline 5 to 8 times slower)
};

/// "fast" or "best" (the spelling of the command line).
const char* toString(ImageQuality quality);
/// The quality named "fast" or "best"; throws core::InputError listing both otherwise.
ImageQuality parseImageQuality(std::string_view name);

struct ImageApproximationOptions {
    std::size_t vertices = 0;   ///< vertex budget (>= 3, <= pixel count)
    ImageMetricOptions metric;  ///< kind and parameters; budget.vertices is set by the pipeline
    FitMethod fit = FitMethod::LeastSquares;
    ImageQuality quality = ImageQuality::Fast;  ///< Best: the slower, stronger setting (see ImageQuality)
    /// Share of the budget left to error-driven insertion (0 = every vertex from the metric sampling).
    /// The defaults of this struct are those of `riemesh image` and the Python module.
    double insertFraction = 0.4;
    int flipRounds = 4;                  ///< data-dependent flip rounds (0 = keep the Delaunay connectivity)
    double insertBatchFraction = 0.15;   ///< insertion batch, fraction of the current vertex count
    int relocationPasses = 12;           ///< vertex relocation passes after the flips (0 = vertices stay)
    double relocationStepPx = 2.0;       ///< largest relocation step, pixels
    int samplingSpacingPx = 4;           ///< node spacing of the sampling grid, pixels (1 = every pixel)
    double boundarySpacingFactor = 1.0;  ///< boundary point spacing relative to sqrt(pixels / sampled vertices)
    /// Keep the sampling metric, on every pixel, in ImageApproximationResult::metric (e.g. to
    /// optimise the mesh in it); off by default, since it holds one tensor per pixel (and the
    /// pipeline then computes the tensors at the sampling grid's nodes only).
    bool keepMetric = false;
    /// Threads inside the image (per-pixel loops of the metric, the fit's bookkeeping, the
    /// rendering); 0 = all the cores the process may run on (its CPU affinity). The result is the
    /// same bit for bit whatever the count.
    int threads = 0;
    /// Called with a stage name as each stage starts ("metric", "sampling", ...), and with
    /// "improve: STEP" as each step of the improvement starts (data_dependent.hpp), and with
    /// "sampling: K of N points" at each quarter of a sampling grid of 2^20 nodes or more (images
    /// from about 4096 x 4096 pixels, where the sampling takes seconds); may be empty.
    std::function<void(const std::string&)> progress;
};

/// Seconds spent in each stage (the first fit runs inside improve; `fit` stays 0).
struct ImageApproximationTimings {
    double metric = 0, sampling = 0, triangulation = 0, fit = 0, improve = 0, render = 0;
    double total() const { return metric + sampling + triangulation + fit + improve + render; }
};

struct ImageApproximationResult {
    core::TriMesh mesh;  ///< covers the pixel rectangle; attributes = vertex values (channels each, 8-bit scale)
    int channels = 0;    ///< 1 (grey) or 3 (B, G, R)
    cv::Mat rendering;   ///< PL rendering at the input size, 8-bit, rounded and clamped
    double psnr = 0;     ///< dB, against the 8-bit reference (image_quality.hpp)
    double ssim = 0;     ///< mean SSIM, averaged over channels
    double psnrBeforeImprove = 0;  ///< dB of the sampled triangulation with fitted values, before data-dependent steps
    std::size_t sampledVertices = 0;   ///< vertices from the metric sampling (boundary included)
    std::size_t insertedVertices = 0;  ///< vertices from error-driven insertion
    std::size_t flips = 0;             ///< data-dependent flips
    std::size_t relocations = 0;       ///< accepted vertex moves
    int exchangeCycles = 0;            ///< exchange cycles kept (ImageQuality::Best)
    double meanAnisotropy = 1;         ///< of the metric (sqrt(l2/l1), mean over pixels)
    /// With keepMetric: the sampling metric on the pixel grid (pixel units, scaled so that a unit
    /// mesh has about the sampled vertex count); empty otherwise.
    core::MetricField metric;
    ImageApproximationTimings timings;
    int threads = 1;  ///< threads that ran (ImageApproximationOptions::threads resolved)
};

/// Runs the pipeline on `image` (see ImageValues for depth/alpha handling). Throws
/// core::InputError for an image smaller than 2 x 2 pixels or a budget below 3 or above the pixel count.
ImageApproximationResult approximateImage(const ImageValues& image, const ImageApproximationOptions& options);

/// After r.mesh was edited (e.g. smoothed or flipped; it must still cover the pixel rectangle):
/// fits its vertex values anew with `fit` and recomputes r.rendering, r.psnr and r.ssim.
void refitImageApproximation(const ImageValues& image, FitMethod fit, ImageApproximationResult& r);

}  // namespace riemesh::imaging
