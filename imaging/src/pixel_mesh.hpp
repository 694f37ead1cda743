#pragma once
/// \file pixel_mesh.hpp (private)
/// An editable triangle mesh of an image's pixel rectangle that knows which pixels each triangle
/// holds: edge flips, triangle splits and vertex moves keep the pixel lists current, so the
/// squared error of a local change is evaluated on the few pixels it touches (data-dependent
/// triangulation).

#include "parallel.hpp"

#include "riemesh/core/trimesh.hpp"
#include "riemesh/imaging/approximation.hpp"
#include "riemesh/imaging/image_values.hpp"
#include "riemesh/imaging/pixel_map.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

namespace riemesh::imaging::detail {

/// One pixel of a PixelList: its index (row * width + column) and its image values.
struct PixelEntry {
    const std::uint32_t* at;
    std::uint32_t p() const { return at[0]; }
    float v(std::size_t k) const {
        float f;
        std::memcpy(&f, at + 1 + k, sizeof f);
        return f;
    }
};

/// The pixels of a triangle with their values, packed (1 + channels words each), so that walking
/// them reads one array in order instead of gathering the image's rows.
class PixelList {
public:
    struct Iterator {
        const std::uint32_t* at;
        std::size_t stride;
        PixelEntry operator*() const { return {at}; }
        Iterator& operator++() {
            at += stride;
            return *this;
        }
        bool operator!=(const Iterator& o) const { return at != o.at; }
    };
    explicit PixelList(std::size_t channels = 1) : stride_(1 + channels) {}
    std::size_t size() const { return words_.size() / stride_; }
    bool empty() const { return words_.empty(); }
    void clear() { words_.clear(); }
    void reserve(std::size_t n) { words_.reserve(n * stride_); }
    Iterator begin() const { return {words_.data(), stride_}; }
    Iterator end() const { return {words_.data() + words_.size(), stride_}; }
    void push(PixelEntry e) { words_.insert(words_.end(), e.at, e.at + stride_); }
    /// Keeps, in order and in place, the entries e with keep(e) true (keep sees each entry at its
    /// place before the call, in order).
    template <class Keep>
    void keepIf(Keep&& keep) {
        std::size_t out = 0;
        for (std::size_t in = 0; in < words_.size(); in += stride_) {
            if (!keep(PixelEntry{words_.data() + in})) continue;
            if (out != in)
                std::copy_n(words_.begin() + std::ptrdiff_t(in), stride_, words_.begin() + std::ptrdiff_t(out));
            out += stride_;
        }
        words_.resize(out);
    }
    /// Appends pixel p with the values v[0 .. channels).
    void push(std::uint32_t p, const float* v) {
        words_.push_back(p);
        for (std::size_t k = 1; k < stride_; ++k) {
            std::uint32_t w;
            std::memcpy(&w, v + k - 1, sizeof w);
            words_.push_back(w);
        }
    }

private:
    std::size_t stride_;
    std::vector<std::uint32_t> words_;
};

class PixelMesh {
public:
    /// `map` must be rasterizeMesh(mesh, image.width, image.height); values vertex-major.
    /// `threads` runs the per-triangle loops (moments, error refreshes, pixel maps); same result.
    PixelMesh(const core::TriMesh& mesh, const PixelMap& map, const ImageValues& image, std::vector<double> values,
              int threads = 1);

    int triangleCount() const { return int(tri_.size()); }
    int vertexCount() const { return int(pos_.size()); }
    const std::vector<double>& values() const { return values_; }
    void setValues(std::vector<double> v) { values_ = std::move(v); }

    /// Squared error of triangle t's pixels (summed over channels), as cached (current after
    /// every edit and refit).
    double triangleError(int t) const { return err_[std::size_t(t)]; }
    /// Sum of triangleError over all triangles.
    double totalError() const;
    /// Pixels held by the triangles.
    std::size_t coveredPixels() const;
    /// Fits the vertex values anew (least squares: conjugate gradients started from the current
    /// values; interpolation: the image at each vertex) and refreshes the cached errors; returns
    /// the mean squared error over covered pixels and channels. `rough` stops the least-squares
    /// iterations at a relative residual of 1e-5 instead of 1e-7 (for refits between edit batches).
    double refit(const FitOptions& fit, bool rough = false);
    /// Flips the edge k of triangle t (corner k to k+1) when the quad is convex, both new triangles
    /// have twice-area >= minDoubleArea and the squared error drops by more than minGain.
    /// Returns the error decrease (0 when not flipped).
    double tryFlip(int t, int k, double minGain, double minDoubleArea);
    /// The pixel of largest squared residual strictly inside t whose split keeps twice-areas >=
    /// minDoubleArea; -1 when there is none.
    long worstInteriorPixel(int t, double minDoubleArea) const;
    /// Splits triangle t at pixel centre `pixel` into three; the new vertex takes the image value.
    /// Returns the new vertex index.
    int splitAtPixel(int t, long pixel);
    /// Triangles around the three edges created by the last split (t and the two new slots).
    std::array<int, 3> lastSplit() const { return lastSplit_; }

    /// Applies edge flips in sweeps until none gains (or maxFlips); returns the number of flips.
    std::size_t flipSweep(std::vector<std::array<int, 2>> queue, double minGain, double minDoubleArea,
                          std::size_t maxFlips);
    /// While set (non-null), every accepted flip sets marks[v] = 1 for the four vertices of its quad.
    void setFlipMarks(std::vector<char>* marks) { flipMarks_ = marks; }
    /// Every interior edge once, as (triangle, corner) pairs.
    std::vector<std::array<int, 2>> interiorEdges() const;
    /// The interior edges of the triangles with a corner v where flags[v] != 0, once each.
    std::vector<std::array<int, 2>> edgesNear(const std::vector<char>& flags) const;

    /// Vertex relocation (connectivity fixed). `buildStars()` must be called after the last
    /// flip or split and before `relocateVertex`.
    void buildStars();
    /// Moves vertex v a step down the gradient of the squared error of its star (values fixed,
    /// then v's own values re-optimised in closed form), trying step lengths maxStepPx, /2, /4
    /// (capped at 0.3 of the shortest incident edge). Corners stay, vertices on a side of the
    /// pixel rectangle slide along it; a step is taken only when every star triangle keeps
    /// twice-area >= minDoubleArea and the error drops by more than minGain. With `interpolate`,
    /// v's values are the image's bilinear samples at its new position instead. Returns the decrease.
    double relocateVertex(int v, double maxStepPx, double minGain, double minDoubleArea, bool interpolate);
    /// Sets flags[u] = 1 for v and every vertex of its star (after buildStars).
    void markStar(int v, std::vector<char>& flags) const;

    /// Renumbers the vertices and the triangles along a Hilbert curve through the pixel rectangle
    /// (pixel_order.cpp), so that passes by index walk the image in space; the mesh, its values
    /// and its pixel lists are unchanged. Call buildStars() again afterwards.
    void reorder();
    /// Undoes every reorder(): the constructor's vertices and triangles get their numbers back,
    /// the ones created since (splits) follow in the order they were created.
    void restoreOrder();

    core::TriMesh toTriMesh() const;
    PixelMap toPixelMap() const;
    /// The same into `map`, reusing its storage (no page faults on repeated refits).
    void toPixelMap(PixelMap& map) const;

private:
    /// The PL function of triangle t on channel k as a plane c[0] + c[1] x + c[2] y; false for a
    /// degenerate triangle.
    bool plane(int t, double (*c)[3]) const;
    /// Squared error of triangle t's pixels, computed.
    double computeError(int t) const;
    /// The same from the cached moments (O(1); for refreshing after a refit).
    double momentError(int t) const;
    /// Recomputes the moments of triangle t from its pixels.
    void computeMoments(int t);
    /// computeMoments and the cached error of t (from them).
    void refresh(int t);
    /// Least-squares values by preconditioned conjugate gradients from the current ones.
    void leastSquares(double regularisation, bool rough);
    double pixelError(long p, int t) const;
    /// Index of the triangle among `cands` that contains pixel p (the best one numerically).
    int owner(const core::Point2& q, const int* cands, int n) const;
    void replaceNeighbour(int x, int p, int q, int with);
    void pushEdges(int t, std::vector<std::array<int, 2>>& queue) const;
    /// Squared error of v's star with v at q and v's values shifted optimally (per channel);
    /// +inf when a star triangle would have twice-area < minDoubleArea. With commit, the move,
    /// the pixel lists and the values are applied. With interpolate, v's values are the image's
    /// samples at q (no optimal shift).
    double starErrorAt(int v, core::Point2 q, double minDoubleArea, bool interpolate, bool commit);
    /// Applies the last starErrorAt trial (v at q): position, values, pixel lists, errors.
    double commitTrial(int v, core::Point2 q, bool interpolate);
    /// Barycentric weights and the PL function of a star triangle as affine functions of (x, y).
    struct StarAffine {
        double w[3][3];  ///< w_j = w[j][0] + w[j][1] x + w[j][2] y
        double f[4][3];  ///< channel k: f[k][0] + f[k][1] x + f[k][2] y
        int iv;          ///< corner of the moving vertex
    };
    /// Sums of a relocation trial (v from p to where af was set up, star s[0 .. n)) from the
    /// triangles' moments, with only the pixels that change triangle summed one by one:
    /// see = sum e^2, sww = sum w_v^2, swe[k] = sum w_v e_k. False (nothing computed) when a
    /// star triangle has no valid moments.
    bool movedStarSums(int v, core::Point2 p, int n, const std::uint32_t* s, const StarAffine* af, double& see,
                       double& sww, double* swe);
    /// The star triangle (index into af[0 .. n)) that owns the pixel (x, y), tried from i (its
    /// triangle before the move) first; wv gets v's barycentric weight there.
    static inline int starOwner(const StarAffine* af, int n, int i, double x, double y, double& wv);
    /// Gradient of the star's squared error with respect to v's position (values fixed); the
    /// error itself goes to `error`.
    core::Point2 starGradient(int v, double& error) const;

    /// Calls fn(t) for every triangle, on threads_ threads (fn must touch only t's data).
    template <class F>
    void forEachTriangle(F&& fn) const {
        parallelChunks(tri_.size(), 1024, threads_, [&](std::size_t, std::size_t b, std::size_t e) {
            for (std::size_t t = b; t < e; ++t) fn(int(t));
        });
    }

    const ImageValues& image_;
    int threads_ = 1;
    std::vector<char>* flipMarks_ = nullptr;
    std::vector<core::Point2> pos_;
    std::vector<std::array<int, 3>> tri_;
    std::vector<std::array<int, 3>> nbr_;  ///< nbr_[t][k]: triangle across edge (corner k, corner k+1), -1 = boundary
    /// Row and column of a pixel index without a division: the row is (p + 1/2) / width
    /// rounded down, with the reciprocal of the width (exact for every index below 2^32).
    struct PixelSplit {
        explicit PixelSplit(int width) : width(std::uint32_t(width)), inverse(1.0 / double(width)) {}
        void operator()(std::uint32_t p, double& x, double& y) const {
            const std::uint32_t row = std::uint32_t((double(p) + 0.5) * inverse);
            y = double(row), x = double(p - row * width);
        }
        std::uint32_t width;
        double inverse;
    };
    std::vector<PixelList> pix_;
    std::vector<double> values_;
    std::vector<double> err_;  ///< cached triangle errors
    /// Pixel sums of a triangle: m = sum w_a w_b (packed symmetric 00 01 02 11 12 22),
    /// r[a][k] = sum w_a I_k, ii = sum over channels of I_k^2; valid = non-degenerate.
    struct Moments {
        double m[6] = {0, 0, 0, 0, 0, 0};
        double r[3][4] = {};
        double ii = 0;
        bool valid = false;
    };
    std::vector<Moments> mom_;  ///< per triangle, current after every edit
    std::array<int, 3> lastSplit_{-1, -1, -1};
    std::vector<std::uint32_t> starStart_, star_;  ///< CSR: triangles around each vertex (buildStars)
    std::vector<std::int8_t> starSlot_;  ///< per triangle: its index in the star of a trial's vertex, -1 = not in it
    PixelSplit split_;                   ///< pixel index to column and row
    PixelList scratchPix_;               ///< star pixels during a relocation trial
    std::vector<int> scratchOwner_;      ///< their triangles
    struct Trial {
        int v = -1;                      ///< vertex of the last relocation trial, -1 = none
        core::Point2 q{0, 0};            ///< its position
        double shift[4] = {0, 0, 0, 0};  ///< optimal change of its values
        double error = 0;                ///< star error there
        core::Point2 from{0, 0};         ///< the vertex's position before the trial
    } trial_;                            ///< the last starErrorAt trial, so that committing it costs no second pass
    PixelList scratchT_, scratchU_;      ///< pixel lists of a flip being committed
    bool trialFromMoments_ = false;      ///< the last trial used movedStarSums (commit from the marks)
    /// Pixel sums of a star triangle in the basis (1, x - o.x, y - o.y) about an origin o:
    /// m = sum phi phi^T, r[k] = sum I_k phi, ii = sum over channels of I_k^2.
    struct RawMoments {
        double m[3][3];
        double r[4][3];
        double ii;
    };
    RawMoments trialRaw_[64];  ///< of the last moment-based trial's new triangles, about trial_.from
    /// The star triangles' moments before a move, about v's position p (star s[0 .. n)).
    void rawMomentsAbout(int v, core::Point2 p, int n, const std::uint32_t* s, RawMoments* raw) const;
    RawMoments rawBase_[64];  ///< rawMomentsAbout of vertex rawBaseV_ while edits_ == rawBaseEdits_
    int rawBaseV_ = -1;
    std::uint64_t edits_ = 0, rawBaseEdits_ = 0;  ///< edits_ counts the changes of pixel lists and stars
    /// Sets triangle t's moments (current corners) from raw ones about `origin`.
    void momentsFromRaw(int t, const RawMoments& raw, core::Point2 origin);
    /// Calls fn(pixel, x, y) for every pixel centre within `margin` (pixels, each axis) of the
    /// triangle (a, b, c), clipped to the image.
    template <class F>
    void forEachPixelNear(const core::Point2& a, const core::Point2& b, const core::Point2& c, double margin,
                          F&& fn) const;
    /// Starts a relocation trial's pixel marks: afterwards mark_[p] < stamp_ for every pixel.
    void nextStamp();
    /// Applies the renumbering order[new] = old to vertices (vOrder) and triangles (tOrder).
    void renumber(const std::vector<int>& vOrder, const std::vector<int>& tOrder);
    /// Since the first reorder(): each vertex's and triangle's number in creation order.
    std::vector<int> vertexId_, triangleId_;
    std::vector<std::int32_t> ownerOf_;  ///< per pixel (row-major): the triangle whose list holds it, -1 = none
    /// Per pixel, the last trial that looked at it: stamp_ (stays) or stamp_ + 1 + its new star index (moves).
    std::vector<std::uint32_t> mark_;
    std::uint32_t stamp_ = 0;
    std::uint64_t trialLeavers_ = 0;  ///< bit i: star triangle i loses pixels in the last moment-based trial
};

}  // namespace riemesh::imaging::detail
