#pragma once
/// \file image_metric.hpp
/// Riemannian metrics derived from images (docs/design.md 2.6), on the pixel grid.
///
/// The metric lives on the pixel centres: a grid with origin (0,0) and spacing 1, node
/// [row i, col j] at (x = j, y = i); or, with `nodeSpacingPx` s > 1, on every s-th pixel
/// (spacing s), the filters still run on every pixel. Image values are on the 8-bit scale (image_values.hpp), so
/// derivatives are in grey levels per pixel (gradient) and grey levels per pixel^2 (Hessian).
/// Every kind produces tensors M; triangles of a unit mesh have size 1/sqrt(l_i) pixels along the
/// eigenvector e_i (docs/design.md 1), and are stretched along the cheap direction e1.
///
/// | kind      | M at a pixel | cheap direction e1 |
/// | --------- | ------------ | ------------------ |
/// | Euclidean | Id | - |
/// | Gradient  | w^2 Id with cost w = eps + abs(grad I_sigma) (speed W = 1/w) | - |
/// | Structure | d^2 (r^-1 e1 e1^T + r e2 e2^T), d^2 = eps^2 + t1 + t2, r = ((eps^2+t1)/(eps^2+t2))^(alpha/2) | along edges (T's eigenvector of the smaller t) |
/// | Hessian   | det(abs(H))^(-1/(2p+2)) abs(H): abs(H) = abs(mu1) e e^T + abs(mu2) e' e'^T, the L^p-optimal shape | eigenvector of the smaller abs(mu) |
/// | Curvature | w^2 Id with w = eps + abs(mu1) + abs(mu2) (speed W = 1/w), or the first fundamental form Id + grad f grad f^T | - |
///
/// T = G_rho * sum over channels of grad I_sigma grad I_sigma^T with eigenvalues t1 >= t2.
/// Colour Hessians: abs(H) summed over channels. Curvature uses the luma as the height field.
///
/// Budget scaling: the number of vertices of a unit mesh is predicted as
/// `unitMeshConstant * integral of sqrt(det M)` (for equilateral unit triangles 2/sqrt(3)); the
/// metric is multiplied by the factor s that makes the prediction equal the budget, with the size
/// and anisotropy bounds applied after scaling (s found by bisection, so the bounds are honoured
/// and the prediction still matches).

#include "riemesh/core/metric_field.hpp"
#include "riemesh/imaging/image_values.hpp"

#include <string>
#include <string_view>

namespace riemesh::imaging {

enum class ImageMetricKind { Euclidean, Gradient, Structure, Hessian, Curvature };

/// "euclidean", "gradient", "structure", "hessian" or "curvature".
const char* toString(ImageMetricKind kind);
/// The kind of that name; throws core::InputError listing the names otherwise.
ImageMetricKind parseImageMetricKind(std::string_view name);

struct GradientMetricOptions {
    double sigmaPx = 1.0;  ///< Gaussian pre-smoothing of the image, pixels (0 = none)
    double epsilon = 2.0;  ///< cost floor eps, grey levels per pixel (larger = more uniform)
};

struct StructureMetricOptions {
    double sigmaPx = 1.0;  ///< smoothing before differentiation, pixels
    double rhoPx = 3.0;    ///< smoothing of the tensor entries, pixels
    double alpha = 0.8;    ///< anisotropy in [0, 1]: 0 = isotropic, 1 = full eigenvalue ratio
    double epsilon = 2.0;  ///< floor eps, grey levels per pixel
};

struct HessianMetricOptions {
    double sigmaPx = 1.2;   ///< Gaussian smoothing before second derivatives, pixels
    double rhoPx = 1.5;     ///< smoothing of the abs(H) entries, pixels (merges the two lobes of an edge)
    double lpExponent = 2;  ///< p of the L^p error the metric is optimal for (2 = mean squared error)
    double floor = 0.05;    ///< floor on abs(mu), grey levels per pixel^2 (keeps flat regions bounded)
};

struct CurvatureMetricOptions {
    double sigmaPx = 1.5;               ///< smoothing of the height field, pixels
    double epsilon = 0.5;               ///< cost floor, grey levels per pixel^2
    bool firstFundamentalForm = false;  ///< true: M = Id + grad f grad f^T (surface metric) instead
    double heightScale = 0.05;  ///< f = heightScale * grey value (pixels per grey level), for the surface metric
};

struct MetricBudgetOptions {
    double vertices = 0;               ///< target vertex count; 0 = no scaling (bounds apply to the raw metric)
    double unitMeshConstant = 1.1547;  ///< vertices per unit of integral sqrt(det M) (2/sqrt(3): equilateral)
    double minSizePx = 1.0;            ///< smallest unit-mesh edge, pixels (ceiling on eigenvalues)
    double maxSizePx = 64.0;           ///< largest unit-mesh edge, pixels (floor on eigenvalues)
    double maxAnisotropy = 8.0;        ///< ceiling on sqrt(l2/l1)
};

struct ImageMetricOptions {
    /// Structure: the best approximation per vertex of the bundled kinds (the measured PSNR table of
    /// the README), the default of `riemesh image`, `riemesh metric` and the Python module alike.
    ImageMetricKind kind = ImageMetricKind::Structure;
    GradientMetricOptions gradient;
    StructureMetricOptions structure;
    HessianMetricOptions hessian;
    CurvatureMetricOptions curvature;
    MetricBudgetOptions budget;
    /// Threads for the per-pixel loops (0 = all cores); the result does not depend on it.
    int threads = 0;
    /// The metric on every s-th pixel only: nodes (w - 1) / s + 1 by (h - 1) / s + 1, spacing s
    /// (pixel units). The filters still run on every pixel; the tensors are those of the full
    /// resolution at the nodes, and the budget counts each node for the pixels it stands for.
    int nodeSpacingPx = 1;
};

struct ImageMetricResult {
    core::MetricField metric;      ///< on the pixel grid (every nodeSpacingPx-th pixel), SPD everywhere
    double scale = 1;              ///< factor s applied to the raw metric
    double predictedVertices = 0;  ///< unitMeshConstant * integral sqrt(det M) after scaling and bounds
    double meanAnisotropy = 1;     ///< mean of sqrt(l2/l1) over pixels (each node for its pixels)
};

/// The metric of `image` (channels as in ImageValues). Throws core::InputError for an empty image or
/// out-of-range options (negative scales, alpha outside [0,1], sizes not positive, ...).
ImageMetricResult imageMetric(const ImageValues& image, const ImageMetricOptions& options = {});

/// The size/anisotropy bounds and budget scaling of a raw metric (see the file comment), in place;
/// each node counts for spacing^2 pixels.
/// Returns the scale and the prediction in an ImageMetricResult (metric moved in).
/// `threads` as in ImageMetricOptions.
ImageMetricResult scaleMetricToBudget(core::MetricField raw, const MetricBudgetOptions& options, int threads = 1);

}  // namespace riemesh::imaging
