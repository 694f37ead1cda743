#include "riemesh/imaging/image_quality.hpp"

#include "riemesh/core/error.hpp"

#include "parallel.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace riemesh::imaging {

namespace {

void checkPair(const cv::Mat& a, const cv::Mat& b, const char* what) {
    if (a.empty() || b.empty()) throw core::InputError(std::string(what) + ": empty picture");
    if (a.size() != b.size() || a.channels() != b.channels())
        throw core::InputError(std::string(what) + ": pictures differ in size or channels (" + std::to_string(a.cols) +
                               "x" + std::to_string(a.rows) + "x" + std::to_string(a.channels()) + " vs " +
                               std::to_string(b.cols) + "x" + std::to_string(b.rows) + "x" +
                               std::to_string(b.channels()) + ")");
    if (a.depth() != CV_8U || b.depth() != CV_8U)
        throw core::InputError(std::string(what) + ": 8-bit pictures expected");
}

constexpr int kSsimWindow = 11;        ///< window side, pixels
constexpr double kSsimSigma = 1.5;     ///< window's Gaussian sigma, pixels
constexpr std::size_t kSsimRows = 16;  ///< rows per chunk (fixed: the sums do not depend on the thread count)

/// Index i of a line of n samples mirrored as BORDER_REFLECT does, repeatedly for short lines.
inline int reflected(int i, int n) {
    if (n == 1) return 0;
    while (i < 0 || i >= n) i = i < 0 ? -i - 1 : 2 * n - 1 - i;
    return i;
}

/// The five Gaussian-windowed moments of two channels along one row: mean x, mean y, and the
/// means of x^2, y^2, xy, each padded by the window's half width on both sides (reflected).
struct MomentRows {
    std::vector<float> v[5], h[5];  // vertical sums (padded), horizontal sums
    explicit MomentRows(std::size_t padded, std::size_t w) {
        for (auto& x : v) x.assign(padded, 0.f);
        for (auto& x : h) x.assign(w, 0.f);
    }
};

/// Channel k of row `row` of an 8-bit picture as floats.
void channelRow(const cv::Mat& m, int row, int k, float* __restrict out) {
    const unsigned char* p = m.ptr<unsigned char>(row);
    const int w = m.cols, ch = m.channels();
    if (ch == 1)
        for (int c = 0; c < w; ++c) out[c] = p[c];
    else
        for (int c = 0; c < w; ++c) out[c] = p[c * ch + k];
}

/// The vertical pass's step for one row of taps: the moments' sums gain g times a row's terms
/// (separate arrays, so that the loop runs on vector registers).
void addMoments(const float* __restrict a, const float* __restrict b, float g, int w, float* __restrict mx,
                float* __restrict my, float* __restrict xx, float* __restrict yy, float* __restrict xy) {
    for (int c = 0; c < w; ++c) {
        const float p = a[c], q = b[c];
        mx[c] += g * p, my[c] += g * q, xx[c] += g * (p * p), yy[c] += g * (q * q), xy[c] += g * (p * q);
    }
}

/// out[c] += g in[c + t] for c in [c0, c1): one tap of the horizontal pass.
void addShifted(const float* __restrict in, float g, int c0, int c1, float* __restrict out) {
    for (int c = c0; c < c1; ++c) out[c] += g * in[c];
}

/// Sum of the SSIM map over columns [c0, w - c0) of one row: the window's vertical pass over
/// the rows `a[t]`, `b[t]` (t < taps, one channel as floats), then its horizontal pass, then the
/// SSIM formula.
double ssimRow(const float* const* a, const float* const* b, int w, int c0, const std::vector<float>& taps,
               MomentRows& m) {
    const int half = int(taps.size() / 2);
    for (auto& v : m.v) std::fill(v.begin(), v.end(), 0.f);
    for (int t = 0; t < int(taps.size()); ++t)
        addMoments(a[t], b[t], taps[std::size_t(t)], w, m.v[0].data() + half, m.v[1].data() + half,
                   m.v[2].data() + half, m.v[3].data() + half, m.v[4].data() + half);
    for (auto& v : m.v)
        for (int i = 0; i < half; ++i) {
            v[std::size_t(i)] = v[std::size_t(half + reflected(i - half, w))];
            v[std::size_t(half + w + i)] = v[std::size_t(half + reflected(w + i, w))];
        }
    for (int q = 0; q < 5; ++q) {
        float* out = m.h[std::size_t(q)].data();
        std::fill(out, out + w, 0.f);
        for (int t = 0; t < int(taps.size()); ++t)
            addShifted(m.v[std::size_t(q)].data() + t, taps[std::size_t(t)], c0, w - c0, out);
    }
    const double c1 = std::pow(0.01 * 255, 2), c2 = std::pow(0.03 * 255, 2);
    double sum = 0;
    for (int c = c0; c < w - c0; ++c) {
        const double a = m.h[0][std::size_t(c)], b = m.h[1][std::size_t(c)];
        const double sxx = m.h[2][std::size_t(c)] - a * a, syy = m.h[3][std::size_t(c)] - b * b,
                     sxy = m.h[4][std::size_t(c)] - a * b;
        sum += ((2 * a * b + c1) * (2 * sxy + c2)) / ((a * a + b * b + c1) * (sxx + syy + c2));
    }
    return sum;
}

}  // namespace

double meanSquaredError8(const cv::Mat& reference, const cv::Mat& approximation) {
    checkPair(reference, approximation, "meanSquaredError8");
    double sum = 0;
    const int n = reference.cols * reference.channels();
    for (int r = 0; r < reference.rows; ++r) {
        const unsigned char* a = reference.ptr<unsigned char>(r);
        const unsigned char* b = approximation.ptr<unsigned char>(r);
        for (int i = 0; i < n; ++i) {
            const double d = double(a[i]) - double(b[i]);
            sum += d * d;
        }
    }
    return sum / (double(reference.total()) * reference.channels());
}

double psnr(const cv::Mat& reference, const cv::Mat& approximation) {
    const double mse = meanSquaredError8(reference, approximation);
    if (mse <= 0) return std::numeric_limits<double>::infinity();
    return 10.0 * std::log10(255.0 * 255.0 / mse);
}

double ssim(const cv::Mat& reference, const cv::Mat& approximation, int threads) {
    checkPair(reference, approximation, "ssim");
    const cv::Mat k = cv::getGaussianKernel(kSsimWindow, kSsimSigma, CV_32F);
    const std::vector<float> taps(k.ptr<float>(0), k.ptr<float>(0) + kSsimWindow);
    const int rows = reference.rows, cols = reference.cols, channels = reference.channels();
    const int r = (rows > 10 && cols > 10) ? kSsimWindow / 2 : 0;  // the border, where the window leaves the image
    const std::size_t n = std::size_t(rows - 2 * r);
    std::vector<double> part((n + kSsimRows - 1) / kSsimRows, 0.0);
    detail::parallelChunks(n, kSsimRows, threads, [&](std::size_t chunk, std::size_t b, std::size_t e) {
        MomentRows m(std::size_t(cols + kSsimWindow - 1), std::size_t(cols));
        const int first = int(b) + r - kSsimWindow / 2, count = int(e - b) + kSsimWindow - 1;
        std::vector<float> fa(static_cast<std::size_t>(count) * std::size_t(cols)), fb(fa.size());
        std::vector<const float*> pa(static_cast<std::size_t>(count)), pb(pa.size());
        double s = 0;
        for (int c = 0; c < channels; ++c) {
            // the chunk's rows (and the window's around them) of channel c as floats, once
            for (int j = 0; j < count; ++j) {
                float *da = fa.data() + std::size_t(j) * std::size_t(cols),
                      *db = fb.data() + std::size_t(j) * std::size_t(cols);
                channelRow(reference, reflected(first + j, rows), c, da);
                channelRow(approximation, reflected(first + j, rows), c, db);
                pa[std::size_t(j)] = da, pb[std::size_t(j)] = db;
            }
            for (std::size_t i = b; i < e; ++i)
                s += ssimRow(pa.data() + (i - b), pb.data() + (i - b), cols, r, taps, m);
        }
        part[chunk] = s;
    });
    double sum = 0;
    for (double x : part) sum += x;
    return sum / (double(rows - 2 * r) * double(cols - 2 * r) * channels);
}

}  // namespace riemesh::imaging
