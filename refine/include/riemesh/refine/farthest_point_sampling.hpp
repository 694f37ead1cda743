#pragma once
/// \file farthest_point_sampling.hpp
/// Farthest point sampling on a grid metric (docs/design.md 2.3).
///
/// 1. Start from the given points (each inserted in turn) or, without any, from the inside
///    node nearest to the centre of the grid rectangle (deterministic).
/// 2. Repeatedly insert the node x of largest distance U(x) = d_M(S, x) to the sample S,
///    by the fast-marching kernel's local update (only nodes whose value decreases are touched).
/// 3. After every insertion record the covering radius eps = max_x U(x).
/// 4. Stop at `maxPoints` points, or once eps <= `targetEps`.
///
/// The farthest node is found with a two-level structure that stays exact under local
/// updates without rescanning the grid: the grid is cut into square blocks, each block keeps
/// (value, node) of its maximum, and a max segment tree sits over the blocks. Values only
/// decrease, so a stored block maximum is an upper bound; when the tree's top entry no longer
/// matches U at its node, that block alone is rescanned, until the top is current.
///
/// The result is an eps-covering (every node within eps of a sample) that is eps-separated
/// (the sample entered at distance eps_k >= eps from all earlier points), up to the kernel's
/// discretisation error. Ties go to the smallest node index: the run is deterministic.

#include "riemesh/core/grid.hpp"
#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/point.hpp"
#include "riemesh/fastmarch/fast_marching.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace riemesh::refine {

/// Why sampling stopped.
enum class SamplingStop {
    NotStarted,      ///< init() not called yet
    Running,         ///< no criterion holds yet
    PointCount,      ///< maxPoints points reached
    CoveringRadius,  ///< eps <= targetEps
    AllNodes,        ///< every node inside the domain is a sample (eps == 0)
};

struct FarthestPointOptions {
    /// Stop when the sample holds this many points (initial points included); 0 = no limit
    /// (then targetEps must be set). Must not exceed the number of nodes inside the domain.
    std::size_t maxPoints = 100;
    /// Stop once the covering radius eps <= targetEps (metric length units); must be > 0 if set.
    std::optional<double> targetEps;
    /// Starting points, physical coordinates (inside the grid and the mask). Empty = one
    /// deterministic start (inside node nearest the grid centre).
    std::vector<core::Point2> initialPoints;
    /// Seed the initial points together, in one propagation, instead of one local update each
    /// (the same covering up to the kernel's rounding; much cheaper for many initial points,
    /// e.g. a sampled boundary). Their eps entries then all hold the covering radius after the
    /// last of them.
    bool seedTogether = false;
    /// Options of the fast-marching kernel (stencil, heap). Stop criteria there must stay off.
    fastmarch::FastMarchOptions marching;
    /// Side of the blocks of the farthest-node structure, in nodes (>= 2).
    int blockNodes = 16;
    /// When > 0: a farthest node whose metric distance to a side of the grid rectangle is below
    /// snapToSides x eps is replaced by its foot on that side (fraction of eps; e.g. 0.3). Keeps
    /// samples off thin strips along the sides, for meshes that cover the rectangle.
    double snapToSides = 0;
};

/// The sample and how it was obtained.
struct FarthestPointResult {
    std::vector<core::Point2> points;  ///< physical positions, in insertion order (label k = point k)
    /// eps[k]: covering radius max_x d_M(points[0..k], x) after inserting point k (metric length
    /// units; +inf while some inside node is unreachable). Non-increasing.
    std::vector<double> eps;
    std::size_t nodesTouched = 0;   ///< nodes whose value decreased, summed over all insertions
    std::size_t nodesAccepted = 0;  ///< nodes accepted by the kernel, summed over all insertions
    std::size_t blockRescans = 0;   ///< blocks of the farthest-node structure rescanned
    SamplingStop stop = SamplingStop::NotStarted;
    fastmarch::FastMarchResult field;  ///< final distance and label maps (label k = points[k])
};

/// Step-wise farthest point sampling: init(), then step() inserts one point.
///
/// Step-wise contract (the same for every step-wise class): init() starts or restarts; step()
/// before init() throws std::logic_error; done() is false before init(); run() calls init()
/// when it has not been called, then step() until done().
class FarthestPointSampler {
public:
    /// Validates the options against the grid and mask (InputError: more points than inside
    /// nodes, targetEps <= 0, no stop criterion, a mask with no inside node, bad start points)
    /// and builds the kernel. `metric` and `mask` must outlive the sampler.
    FarthestPointSampler(const core::MetricField& metric, FarthestPointOptions options = {},
                         const core::Grid2<std::uint8_t>* mask = nullptr);
    ~FarthestPointSampler();
    FarthestPointSampler(FarthestPointSampler&&) noexcept;
    FarthestPointSampler& operator=(FarthestPointSampler&&) noexcept;

    /// Forgets the sample and inserts the initial points (or the deterministic start).
    void init();
    /// Inserts the current farthest node; false (nothing done) when done().
    bool step();
    /// True when a stop criterion holds.
    bool done() const;
    /// init() if needed, then step() until done(); returns why it stopped.
    SamplingStop run();
    /// Inserts an arbitrary point (e.g. for triangulation repair); returns nodes touched.
    std::size_t insert(const core::Point2& p);

    SamplingStop stopReason() const;
    /// Current covering radius (metric length units; +inf before any point).
    double eps() const;
    /// Node of largest distance now and its value.
    std::pair<std::size_t, double> farthest() const;
    const std::vector<core::Point2>& points() const;
    const std::vector<double>& epsHistory() const;
    std::size_t nodesTouched() const;
    /// Nodes inside the domain mask (all nodes without one).
    std::size_t insideNodes() const;
    /// The kernel (distance, labels, sources). Insert through the sampler, not directly.
    const fastmarch::FastMarcher& marcher() const;
    fastmarch::FastMarcher& marcher();
    /// Bytes of the sampler's data (kernel included, metric not included).
    std::size_t memoryBytes() const;
    /// Copies the current state into a result.
    FarthestPointResult result() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// One-shot farthest point sampling.
FarthestPointResult farthestPointSampling(const core::MetricField& metric, const FarthestPointOptions& options = {},
                                          const core::Grid2<std::uint8_t>* mask = nullptr);

/// Name of a stop reason ("point count", ...), for messages.
const char* toString(SamplingStop s);

}  // namespace riemesh::refine
