#include "riemesh/imaging/image_metric.hpp"

#include "riemesh/core/enum_names.hpp"
#include "riemesh/core/error.hpp"

#include "parallel.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace riemesh::imaging {

namespace {
constexpr core::EnumName<ImageMetricKind> kKindNames[] = {{ImageMetricKind::Euclidean, "euclidean"},
                                                          {ImageMetricKind::Gradient, "gradient"},
                                                          {ImageMetricKind::Structure, "structure"},
                                                          {ImageMetricKind::Hessian, "hessian"},
                                                          {ImageMetricKind::Curvature, "curvature"}};
}  // namespace

const char* toString(ImageMetricKind kind) { return core::nameOf(kind, kKindNames); }

ImageMetricKind parseImageMetricKind(std::string_view name) { return core::parseName(name, kKindNames, "metric kind"); }

namespace {

using core::Tensor2;

void requireNonNegative(double v, const char* name) {
    if (!(v >= 0) || !std::isfinite(v))
        throw core::InputError(std::string("image metric: ") + name + " must be finite and >= 0, got " +
                               std::to_string(v));
}
void requirePositive(double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v))
        throw core::InputError(std::string("image metric: ") + name + " must be finite and > 0, got " +
                               std::to_string(v));
}

cv::Mat smoothed(const cv::Mat& m, double sigma) {
    if (sigma <= 0) return m.clone();
    cv::Mat out;
    cv::GaussianBlur(m, out, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
    return out;
}

/// d^(dx,dy) of an image with 3x3 Sobel kernels scaled to unit-spacing derivatives (same depth).
cv::Mat derivative(const cv::Mat& m, int dx, int dy) {
    cv::Mat out;
    const double scale = (dx + dy == 1) ? 1.0 / 8.0 : 1.0 / 4.0;
    cv::Sobel(m, out, m.depth(), dx, dy, 3, scale, 0, cv::BORDER_REFLECT);
    return out;
}

/// The channels as CV_64F images (second derivatives need the precision).
std::vector<cv::Mat> channels64(const ImageValues& image) {
    std::vector<cv::Mat> out;
    for (int k = 0; k < image.channels; ++k) {
        cv::Mat c;
        channelOf(image, k).convertTo(c, CV_64F);
        out.push_back(c);
    }
    return out;
}

/// The metric's grid: every s-th pixel, (w - 1) / s + 1 by (h - 1) / s + 1 nodes, spacing s.
core::GridGeometry nodeGrid(const ImageValues& image, int s) {
    core::GridGeometry g;
    g.width = (image.width - 1) / s + 1;
    g.height = (image.height - 1) / s + 1;
    g.spacing = double(s);
    return g;
}

/// Fills t(r, c) = f(pixel row r * s, pixel column c * s) over the node grid, by fixed row chunks.
template <class F>
void fillNodes(core::Grid2<Tensor2>& t, int s, int threads, F&& f) {
    detail::parallelChunks(std::size_t(t.height()), 8, threads, [&](std::size_t, std::size_t r0, std::size_t r1) {
        for (int r = int(r0); r < int(r1); ++r)
            for (int c = 0; c < t.width(); ++c) t(r, c) = f(r * s, c * s);
    });
}

/// Isotropic metric w^2 Id from a CV_64F cost image, on every s-th pixel.
core::MetricField fromCost(const ImageValues& image, const cv::Mat& cost, int s, int threads) {
    core::Grid2<Tensor2> t(nodeGrid(image, s));
    fillNodes(t, s, threads, [&](int r, int c) { return Tensor2::isotropic(cost.at<double>(r, c)); });
    return core::MetricField(std::move(t));
}

core::MetricField gradientMetric(const ImageValues& image, const GradientMetricOptions& o, int s, int threads) {
    requireNonNegative(o.sigmaPx, "gradient sigmaPx");
    requirePositive(o.epsilon, "gradient epsilon");
    cv::Mat g2 = cv::Mat::zeros(image.height, image.width, CV_64F);
    for (const cv::Mat& ch : channels64(image)) {
        const cv::Mat s = smoothed(ch, o.sigmaPx);
        const cv::Mat gx = derivative(s, 1, 0), gy = derivative(s, 0, 1);
        g2 += gx.mul(gx) + gy.mul(gy);
    }
    cv::Mat cost;
    cv::sqrt(g2, cost);
    cost += o.epsilon;
    return fromCost(image, cost, s, threads);
}

/// Nodes per chunk of the budget's sums (fixed, so that results do not depend on the thread count).
constexpr std::size_t kNodeChunk = 1 << 14;

/// Index i of a line of n samples mirrored at its ends as BORDER_REFLECT does (fedcba|abcdef),
/// repeatedly for kernels longer than the line.
inline int reflected(int i, int n) {
    if (n == 1) return 0;
    while (i < 0 || i >= n) i = i < 0 ? -i - 1 : 2 * n - 1 - i;
    return i;
}

/// The Gaussian taps OpenCV's GaussianBlur uses on float images for this sigma (a single tap
/// 1 for sigma 0: no smoothing).
std::vector<float> gaussianTaps(double sigma) {
    if (sigma <= 0) return {1.0f};
    const int size = cvRound(sigma * 4 * 2 + 1) | 1;
    const cv::Mat k = cv::getGaussianKernel(size, sigma, CV_32F);
    return std::vector<float>(k.ptr<float>(0), k.ptr<float>(0) + size);
}

/// Node rows of the metric computed together: one strip of the image's rows at a time, so the
/// derivative buffers hold a few hundred rows instead of the whole picture.
constexpr int kStripPixelRows = 256;

/// The derivatives gx, gy of one strip (pixel rows y0 .. y0 + gx.rows) and the node rows they serve.
struct DerivativeStrip {
    cv::Mat gx, gy;
    int y0 = 0, nodeRow0 = 0, nodeRow1 = 0;
};

/// T = G_rho * (gx gx^T) added to (txx, txy, tyy) at the strip's nodes (every s-th pixel): per
/// node row, the vertical pass over full pixel rows (the products formed on the fly), then the
/// horizontal pass at the node columns. The same sums as blurring the full-resolution products
/// and keeping every s-th pixel, for 1/s of the vertical and 1/s^2 of the horizontal work.
void addSmoothedProducts(const DerivativeStrip& d, int h, const std::vector<float>& taps, int s, int threads, int nw,
                         std::vector<float>& txx, std::vector<float>& txy, std::vector<float>& tyy) {
    const int w = d.gx.cols, half = int(taps.size() / 2);
    const std::size_t rows = std::size_t(d.nodeRow1 - d.nodeRow0);
    detail::parallelChunks(rows, 8, threads, [&](std::size_t, std::size_t r0, std::size_t r1) {
        std::vector<float> vxx(static_cast<std::size_t>(w)), vxy(vxx.size()), vyy(vxx.size());
        for (int r = d.nodeRow0 + int(r0); r < d.nodeRow0 + int(r1); ++r) {
            std::fill(vxx.begin(), vxx.end(), 0.f), std::fill(vxy.begin(), vxy.end(), 0.f);
            std::fill(vyy.begin(), vyy.end(), 0.f);
            for (int k = 0; k < int(taps.size()); ++k) {
                const int y = reflected(r * s + k - half, h) - d.y0;
                const float *px = d.gx.ptr<float>(y), *py = d.gy.ptr<float>(y), g = taps[std::size_t(k)];
                for (int x = 0; x < w; ++x) {
                    const float a = px[x], b = py[x];
                    vxx[std::size_t(x)] += g * (a * a), vxy[std::size_t(x)] += g * (a * b);
                    vyy[std::size_t(x)] += g * (b * b);
                }
            }
            for (int c = 0; c < nw; ++c) {
                float sxx = 0, sxy = 0, syy = 0;
                for (int k = 0; k < int(taps.size()); ++k) {
                    const auto x = std::size_t(reflected(c * s + k - half, w));
                    const float g = taps[std::size_t(k)];
                    sxx += g * vxx[x], sxy += g * vxy[x], syy += g * vyy[x];
                }
                const std::size_t i = std::size_t(r) * std::size_t(nw) + std::size_t(c);
                txx[i] += sxx, txy[i] += sxy, tyy[i] += syy;
            }
        }
    });
}

/// Channel k's derivatives on the pixel rows [lo, hi): the rows around them smoothed by sigma
/// (enough of them that the rows used are those of the whole picture's smoothing), then the
/// Sobel kernels on a view of [lo, hi) that reads the smoothed rows beside it (OpenCV filters a
/// view with the pixels outside it, and reflects only at the picture's border).
void derivativesOfRows(const cv::Mat& picture, int k, double sigma, int lo, int hi, cv::Mat& channel, cv::Mat& smooth,
                       DerivativeStrip& d) {
    const int h = picture.rows, blurHalf = sigma > 0 ? (cvRound(sigma * 8 + 1) | 1) / 2 : 0;
    const int e0 = std::max(0, lo - 1 - blurHalf), e1 = std::min(h, hi + 1 + blurHalf);
    if (picture.channels() == 1)
        channel = picture.rowRange(e0, e1);  // a view: the smoothing reads the rows beside it too
    else
        cv::extractChannel(picture.rowRange(e0, e1), channel, k);
    if (sigma > 0)
        cv::GaussianBlur(channel, smooth, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
    else
        channel.copyTo(smooth);
    const cv::Mat rows = smooth.rowRange(lo - e0, hi - e0);
    d.gx = derivative(rows, 1, 0), d.gy = derivative(rows, 0, 1);
    d.y0 = lo;
}

core::MetricField structureMetric(const ImageValues& image, const StructureMetricOptions& o, int s, int threads) {
    requireNonNegative(o.sigmaPx, "structure sigmaPx");
    requireNonNegative(o.rhoPx, "structure rhoPx");
    requirePositive(o.epsilon, "structure epsilon");
    if (!(o.alpha >= 0 && o.alpha <= 1)) throw core::InputError("image metric: structure alpha must be in [0, 1]");
    core::Grid2<Tensor2> t(nodeGrid(image, s));
    std::vector<float> txx(t.size(), 0.f), txy(t.size(), 0.f), tyy(t.size(), 0.f);
    const std::vector<float> taps = gaussianTaps(o.rhoPx);
    const int h = image.height, half = int(taps.size() / 2), perStrip = std::max(1, kStripPixelRows / s);
    const cv::Mat picture(h, image.width, CV_32FC(image.channels), const_cast<float*>(image.data.data()));
    cv::Mat channel, smooth;
    DerivativeStrip d;
    for (int r0 = 0; r0 < t.height(); r0 += perStrip) {
        d.nodeRow0 = r0, d.nodeRow1 = std::min(t.height(), r0 + perStrip);
        const int lo = std::max(0, r0 * s - half), hi = std::min(h, (d.nodeRow1 - 1) * s + half + 1);
        for (int k = 0; k < image.channels; ++k) {
            derivativesOfRows(picture, k, o.sigmaPx, lo, hi, channel, smooth, d);
            addSmoothedProducts(d, h, taps, s, threads, t.width(), txx, txy, tyy);
        }
    }
    const double e2 = o.epsilon * o.epsilon;
    detail::parallelChunks(t.size(), kNodeChunk, threads, [&](std::size_t, std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i) {
            const double a = txx[i], b = txy[i], d = tyy[i];
            const double half = 0.5 * (a + d), rad = std::hypot(0.5 * (a - d), b);
            const double t1 = std::max(half + rad, 0.0), t2 = std::max(half - rad, 0.0);  // t1 >= t2
            const double d2 = e2 + t1 + t2;
            const double ratio = std::pow((e2 + t1) / (e2 + t2), 0.5 * o.alpha);
            // cheap along the edge (T's eigenvector of t2), expensive across it (the gradient
            // direction, projector P = (T - t2 Id) / (t1 - t2)): d2/ratio Id + d2 (ratio - 1/ratio) P
            const double lo = d2 / ratio, k = rad > 0 ? (d2 * ratio - lo) / (2 * rad) : 0.0;
            const double m = half - rad;
            t[i] = Tensor2(lo + k * (a - m), k * b, lo + k * (d - m));
        }
    });
    return core::MetricField(std::move(t));
}

/// abs(A) = (A^2 + abs(det A) Id) / sqrt(tr A^2 + 2 abs(det A)) of a symmetric 2x2 matrix
/// (p, q; q, r): the same eigenvectors, eigenvalues abs(mu); no trigonometry.
inline Tensor2 absOf(double p, double q, double r) {
    const double det = std::abs(p * r - q * q), q2 = q * q;
    const double n = std::sqrt(p * p + 2 * q2 + r * r + 2 * det);
    if (!(n > 0)) return Tensor2(0, 0, 0);
    return Tensor2((p * p + q2 + det) / n, q * (p + r) / n, (r * r + q2 + det) / n);
}

/// Per-pixel abs(H) summed over channels, entries smoothed by rho.
void absHessian(const ImageValues& image, double sigma, double rho, int threads, cv::Mat& hxx, cv::Mat& hxy,
                cv::Mat& hyy) {
    hxx = cv::Mat::zeros(image.height, image.width, CV_64F), hxy = hxx.clone(), hyy = hxx.clone();
    for (const cv::Mat& ch : channels64(image)) {
        const cv::Mat s = smoothed(ch, sigma);
        const cv::Mat dxx = derivative(s, 2, 0), dxy = derivative(s, 1, 1), dyy = derivative(s, 0, 2);
        detail::parallelChunks(std::size_t(image.height), 8, threads, [&](std::size_t, std::size_t r0, std::size_t r1) {
            for (int r = int(r0); r < int(r1); ++r) {
                const double *pxx = dxx.ptr<double>(r), *pxy = dxy.ptr<double>(r), *pyy = dyy.ptr<double>(r);
                double *oxx = hxx.ptr<double>(r), *oxy = hxy.ptr<double>(r), *oyy = hyy.ptr<double>(r);
                for (int c = 0; c < image.width; ++c) {
                    const Tensor2 a = absOf(pxx[c], pxy[c], pyy[c]);
                    oxx[c] += a.m11, oxy[c] += a.m12, oyy[c] += a.m22;
                }
            }
        });
    }
    hxx = smoothed(hxx, rho), hxy = smoothed(hxy, rho), hyy = smoothed(hyy, rho);
}

core::MetricField hessianMetric(const ImageValues& image, const HessianMetricOptions& o, int s, int threads) {
    requireNonNegative(o.sigmaPx, "hessian sigmaPx");
    requireNonNegative(o.rhoPx, "hessian rhoPx");
    requirePositive(o.floor, "hessian floor");
    if (!(o.lpExponent >= 1) || !std::isfinite(o.lpExponent))
        throw core::InputError("image metric: hessian lpExponent must be >= 1");
    cv::Mat hxx, hxy, hyy;
    absHessian(image, o.sigmaPx, o.rhoPx, threads, hxx, hxy, hyy);
    const double power = -1.0 / (2.0 * o.lpExponent + 2.0);
    core::Grid2<Tensor2> t(nodeGrid(image, s));
    fillNodes(t, s, threads, [&](int r, int c) {
        const core::TensorEigen e = Tensor2(hxx.at<double>(r, c), hxy.at<double>(r, c), hyy.at<double>(r, c)).eigen();
        const double a = std::max(e.l1, o.floor), b = std::max(e.l2, o.floor);  // a: smaller abs(mu), e.e1
        const double f = std::pow(a * b, power);
        return Tensor2::fromEigen(f * a, f * b, e.angleRad);
    });
    return core::MetricField(std::move(t));
}

core::MetricField curvatureMetric(const ImageValues& image, const CurvatureMetricOptions& o, int s, int threads) {
    requireNonNegative(o.sigmaPx, "curvature sigmaPx");
    requirePositive(o.epsilon, "curvature epsilon");
    requirePositive(o.heightScale, "curvature heightScale");
    cv::Mat luma;
    lumaOf(image).convertTo(luma, CV_64F);
    const cv::Mat sm = smoothed(luma, o.sigmaPx);
    core::Grid2<Tensor2> t(nodeGrid(image, s));
    if (o.firstFundamentalForm) {
        const cv::Mat gx = derivative(sm, 1, 0) * o.heightScale, gy = derivative(sm, 0, 1) * o.heightScale;
        fillNodes(t, s, threads, [&](int r, int c) {
            const double fx = gx.at<double>(r, c), fy = gy.at<double>(r, c);
            return Tensor2(1 + fx * fx, fx * fy, 1 + fy * fy);
        });
        return core::MetricField(std::move(t));
    }
    const cv::Mat dxx = derivative(sm, 2, 0), dxy = derivative(sm, 1, 1), dyy = derivative(sm, 0, 2);
    fillNodes(t, s, threads, [&](int r, int c) {
        const core::TensorEigen e = Tensor2(dxx.at<double>(r, c), dxy.at<double>(r, c), dyy.at<double>(r, c)).eigen();
        return Tensor2::isotropic(o.epsilon + std::abs(e.l1) + std::abs(e.l2));
    });
    return core::MetricField(std::move(t));
}

/// Eigenvalues of every node of the raw metric.
struct RawEigen {
    std::vector<double> l1, l2;
};

/// Applies scale s and the bounds to one node's eigenvalues.
inline void bounded(double s, double l1, double l2, double lmin, double lmax, double aniso2, double& a, double& b) {
    b = std::clamp(s * l2, lmin, lmax);
    a = std::clamp(s * l1, lmin, lmax);
    a = std::max(a, b / aniso2);
}

/// Sum of f(i) over [0, n), by fixed chunks summed in order (the same bits for any thread count).
template <class F>
double chunkedSum(std::size_t n, int threads, F&& f) {
    std::vector<double> part((n + kNodeChunk - 1) / kNodeChunk, 0.0);
    detail::parallelChunks(n, kNodeChunk, threads, [&](std::size_t k, std::size_t b, std::size_t e) {
        double s = 0;
        for (std::size_t i = b; i < e; ++i) s += f(i);
        part[k] = s;
    });
    double sum = 0;
    for (double x : part) sum += x;
    return sum;
}

/// Pixel area each node stands for: the extents of its row and column (the last ones may be short).
struct NodeAreas {
    std::vector<double> row, col;
    double operator()(std::size_t i) const { return row[i / col.size()] * col[i % col.size()]; }
};

/// Pixels of a line of n that node k (at pixel k s) stands for: those nearer to it than to the
/// other nodes, [k s - s / 2, k s - s / 2 + s) clipped to the line (the last node up to its end).
std::vector<double> extents(int nodes, int s, int pixels) {
    std::vector<double> out(static_cast<std::size_t>(nodes));
    for (int k = 0; k < nodes; ++k) {
        const int lo = std::max(0, k * s - s / 2), hi = k + 1 == nodes ? pixels : k * s - s / 2 + s;
        out[std::size_t(k)] = double(hi - lo);
    }
    return out;
}

double predicted(const RawEigen& e, const NodeAreas& area, double s, double lmin, double lmax, double aniso2, double c,
                 int threads) {
    return c * chunkedSum(e.l1.size(), threads, [&](std::size_t i) {
               double a, b;
               bounded(s, e.l1[i], e.l2[i], lmin, lmax, aniso2, a, b);
               return area(i) * std::sqrt(a * b);
           });
}

/// The scale s at which `predict(s)` (non-decreasing) meets `target`, starting from the guess
/// exp(x0): the bracket grows by e until it holds the target (within [x0 - 30, x0 + 30]), then
/// regula falsi (Illinois) on log(predict) against log(s); the prediction is about proportional
/// to s, so a few evaluations reach the relative tolerance.
template <class F>
double scaleForBudget(F&& predict, double target, double x0) {
    const double logTarget = std::log(target);
    auto f = [&](double x) { return std::log(std::max(predict(std::exp(x)), 1e-300)) - logTarget; };
    double lo = x0, hi = x0, flo = f(x0), fhi = flo;
    if (std::abs(flo) < 1e-10) return std::exp(x0);
    for (double step = 1; flo > 0 && step <= 30; step += 1) hi = lo, fhi = flo, lo = x0 - step, flo = f(lo);
    for (double step = 1; fhi < 0 && step <= 30; step += 1) lo = hi, flo = fhi, hi = x0 + step, fhi = f(hi);
    if (flo >= 0) return std::exp(lo);
    if (fhi <= 0) return std::exp(hi);
    int side = 0;
    for (int it = 0; it < 100 && hi - lo > 1e-12; ++it) {
        const double x = (lo * fhi - hi * flo) / (fhi - flo);
        const double fx = f(x);
        if (std::abs(fx) < 1e-10) return std::exp(x);
        if (fx < 0) {
            lo = x, flo = fx;
            if (side == -1) fhi *= 0.5;
            side = -1;
        } else {
            hi = x, fhi = fx;
            if (side == 1) flo *= 0.5;
            side = 1;
        }
    }
    return std::exp(0.5 * (lo + hi));
}

/// scaleMetricToBudget with each node counted for `area(i)` pixels.
ImageMetricResult scaleToBudget(core::MetricField raw, const MetricBudgetOptions& o, int threads,
                                const NodeAreas& area) {
    requireNonNegative(o.vertices, "budget vertices");
    requirePositive(o.unitMeshConstant, "budget unitMeshConstant");
    requirePositive(o.minSizePx, "budget minSizePx");
    requirePositive(o.maxSizePx, "budget maxSizePx");
    if (!(o.maxSizePx >= o.minSizePx)) throw core::InputError("image metric: maxSizePx must be >= minSizePx");
    if (!(o.maxAnisotropy >= 1)) throw core::InputError("image metric: maxAnisotropy must be >= 1");
    const double lmin = 1.0 / (o.maxSizePx * o.maxSizePx), lmax = 1.0 / (o.minSizePx * o.minSizePx);
    const double aniso2 = o.maxAnisotropy * o.maxAnisotropy;
    RawEigen e;
    const std::size_t n = raw.tensors().size();
    e.l1.resize(n), e.l2.resize(n);
    const double rawSum = chunkedSum(n, threads, [&](std::size_t i) {
        const Tensor2& m = raw.node(i);
        const double half = 0.5 * (m.m11 + m.m22), rad = std::hypot(0.5 * (m.m11 - m.m22), m.m12);
        e.l1[i] = std::max(half - rad, 1e-300), e.l2[i] = std::max(half + rad, 1e-300);
        return area(i) * std::sqrt(e.l1[i] * e.l2[i]);
    });
    double s = 1;
    if (o.vertices > 0 && rawSum > 0) {
        const double s0 = std::log(o.vertices / (o.unitMeshConstant * rawSum));
        s = scaleForBudget(
            [&](double x) { return predicted(e, area, x, lmin, lmax, aniso2, o.unitMeshConstant, threads); },
            o.vertices, s0);
    }
    ImageMetricResult r;
    r.scale = s;
    const double anisoSum = chunkedSum(n, threads, [&](std::size_t i) {
        double a, b;
        bounded(s, e.l1[i], e.l2[i], lmin, lmax, aniso2, a, b);
        // same eigenvectors, eigenvalues (a, b): a Id + (b - a) P, P the projector on the l2 eigenvector
        Tensor2& m = raw.tensors()[i];
        const double gap = e.l2[i] - e.l1[i];
        const double k = gap > 1e-12 * e.l2[i] ? (b - a) / gap : 0.0;
        m = k == 0.0 ? Tensor2(0.5 * (a + b), 0, 0.5 * (a + b))
                     : Tensor2(a + k * (m.m11 - e.l1[i]), k * m.m12, a + k * (m.m22 - e.l1[i]));
        return area(i) * std::sqrt(b / a);
    });
    r.predictedVertices = predicted(e, area, s, lmin, lmax, aniso2, o.unitMeshConstant, threads);
    const double pixels = chunkedSum(n, threads, area);
    r.meanAnisotropy = n ? anisoSum / pixels : 1.0;
    r.metric = std::move(raw);
    return r;
}

}  // namespace

ImageMetricResult scaleMetricToBudget(core::MetricField raw, const MetricBudgetOptions& o, int threads) {
    const core::GridGeometry& g = raw.geometry();
    const int s = std::max(1, int(std::lround(g.spacing)));
    const NodeAreas area{extents(g.height, s, g.height * s), extents(g.width, s, g.width * s)};
    return scaleToBudget(std::move(raw), o, threads, area);
}

ImageMetricResult imageMetric(const ImageValues& image, const ImageMetricOptions& options) {
    if (image.width < 1 || image.height < 1 || image.channels < 1)
        throw core::InputError("image metric: the image is empty");
    if (options.nodeSpacingPx < 1)
        throw core::InputError("image metric: nodeSpacingPx must be >= 1, got " +
                               std::to_string(options.nodeSpacingPx));
    const int s = options.nodeSpacingPx, threads = detail::resolveThreads(options.threads);
    core::MetricField raw;
    switch (options.kind) {
        case ImageMetricKind::Euclidean:
            raw = core::MetricField::euclidean(nodeGrid(image, s));
            break;
        case ImageMetricKind::Gradient:
            raw = gradientMetric(image, options.gradient, s, threads);
            break;
        case ImageMetricKind::Structure:
            raw = structureMetric(image, options.structure, s, threads);
            break;
        case ImageMetricKind::Hessian:
            raw = hessianMetric(image, options.hessian, s, threads);
            break;
        case ImageMetricKind::Curvature:
            raw = curvatureMetric(image, options.curvature, s, threads);
            break;
    }
    const core::GridGeometry& g = raw.geometry();
    const NodeAreas area{extents(g.height, s, image.height), extents(g.width, s, image.width)};
    ImageMetricResult r = scaleToBudget(std::move(raw), options.budget, threads, area);
    r.metric.validate(std::string("image metric (") + toString(options.kind) + ")");
    return r;
}

}  // namespace riemesh::imaging
