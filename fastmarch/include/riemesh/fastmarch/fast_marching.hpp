#pragma once
/// \file fast_marching.hpp
/// Anisotropic fast marching over a grid metric, with labels and local updates (docs/design.md 2.1).
///
/// Computes U(x) = min over sources s of (start(s) + d_M(s, x)) on the nodes of the metric's
/// grid, and the label of the minimising source (the Riemannian Voronoi segmentation).
///
/// Sources sit at arbitrary physical positions. Each one gives the exact local distance
/// start + |x - s|_{M(s)} to O(1) nodes only: the four corners of the grid cell holding s
/// and, optionally, the stencil neighbours of the node nearest to s (at most 4 + 8 nodes).
/// Everything else comes from the scheme, so the accuracy figures are the scheme's own.
///
/// Nodes outside the optional mask, and nodes no front reaches, keep +infinity and label -1.
///
/// Local update: FastMarcher keeps its state, so a source added to a finished result
/// (insert()) propagates only through the nodes whose value decreases; its cost tracks the
/// size of the new Voronoi cell, not the grid. Nothing is cleared per insertion.

#include "riemesh/core/grid.hpp"
#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/point.hpp"
#include "riemesh/fastmarch/stencil.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace riemesh::fastmarch {

/// Priority queue implementation (Lazy and Mutable are Boost.Heap 4-ary heaps).
enum class HeapKind {
    Lazy,     ///< plain heap; a lowered node is pushed again and stale entries are skipped
    Mutable,  ///< mutable heap with one handle per node; lowered nodes are updated in place
    Radix,    ///< monotone radix heap over the values' bits, lazy like Lazy (exact order)
};

/// Why a propagation stopped.
enum class StopReason {
    Exhausted,       ///< no Trial node left: every reachable node is final
    DistanceBound,   ///< the next node's value exceeds FastMarchOptions::maxDistance
    NodeCount,       ///< FastMarchOptions::maxAccepted nodes accepted in this propagation
    TargetsReached,  ///< every target point's cell corners are final
};

/// A point source.
struct Source {
    core::Point2 position{0, 0};  ///< physical position (inside the grid and the mask)
    int label = -1;               ///< label written to the label map; -1 = the source's index
    double startValue = 0;        ///< value at the source, metric length units (>= 0 not required)
};

struct FastMarchOptions {
    StencilKind stencil = StencilKind::Adaptive;  ///< adaptive (causal) or 8-neighbour
    HeapKind heap = HeapKind::Lazy;               ///< lazy measured faster (tools/bench)
    /// Stop before accepting a node whose value exceeds this (metric length units).
    double maxDistance = std::numeric_limits<double>::infinity();
    /// Stop after this many nodes were accepted in one propagation (nodes).
    std::size_t maxAccepted = std::numeric_limits<std::size_t>::max();
    /// Physical points; when non-empty, stop once the corners of the grid cells holding all of
    /// them are final. Meant for a few points (checked per accepted node).
    std::vector<core::Point2> targets;
    /// Also give the exact local distance to the stencil neighbours of the node nearest to each
    /// source (at most 6 or 8 more nodes); off = the four cell corners only.
    bool exactStencilNeighbours = true;
};

/// What a (finished or stopped) propagation produced.
struct FastMarchResult {
    core::Grid2<double> distance;      ///< U per node, metric length units; +inf = unreached
    core::Grid2<std::int32_t> labels;  ///< label of the source U came from; -1 = unreached
    std::vector<Source> sources;       ///< the sources, labels filled in
    std::size_t accepted = 0;          ///< nodes accepted (re-acceptances in local updates count)
    std::size_t touched = 0;           ///< nodes whose value decreased, counted per decrease into Trial
    StopReason stop = StopReason::Exhausted;
    StencilKind stencil = StencilKind::Adaptive;  ///< stencil used (geodesic paths need it)
};

/// Step-wise fast marching with local updates.
///
/// A *propagation* starts with the first addSource() after construction, init(), or a
/// propagation that is done(); the counters acceptedInPropagation() / touchedInPropagation()
/// and the stop criteria refer to it. Values only ever decrease, so adding sources to a
/// finished result is a local update.
///
/// Unlike the other step-wise classes, the constructor leaves the marcher initialised (as
/// init() does), so step() and run() work on a fresh marcher: with no source it is done().
class FastMarcher {
public:
    /// Builds the stencils (once). Throws InputError for a metric that is not SPD or not
    /// finite at some node (naming it) and for a mask whose size differs from the grid.
    /// The metric must outlive the marcher.
    FastMarcher(const core::MetricField& metric, FastMarchOptions options = {},
                const core::Grid2<std::uint8_t>* mask = nullptr);
    ~FastMarcher();
    FastMarcher(FastMarcher&&) noexcept;
    FastMarcher& operator=(FastMarcher&&) noexcept;

    /// Forgets every source: all values +inf, labels -1. O(grid).
    void init();
    /// Seeds a source (exact local distance to O(1) nodes); returns its label. Throws
    /// InputError naming the point when it is outside the grid or the mask.
    int addSource(const Source& source);
    /// Accepts one node; returns false (and does nothing) when done().
    bool step();
    /// True when a stop criterion holds (see stopReason()).
    bool done() const;
    /// Steps until done(); returns why it stopped.
    StopReason run();
    /// Local update: addSource() then run(); returns the number of nodes it touched.
    std::size_t insert(const Source& source);
    /// Local re-march (values may rise): forgets the values and labels of `nodes` (walls are
    /// skipped) and starts a propagation into them from the settled nodes around them (their
    /// stencil and grid neighbours), whose values stay. Add the sources that now lie in or near
    /// the region, then run(). The result equals a full march from the new sources when no
    /// value outside the region depended on the old values inside it (the caller reopens a
    /// margin, e.g. the cells around the ones that changed). Returns the number of settled
    /// nodes the front starts from. Throws std::logic_error unless the queue is empty (a
    /// propagation stopped early cannot be reopened) and InputError for a node off the grid.
    std::size_t reopen(const std::vector<std::uint32_t>& nodes);
    /// Replaces the state by `result` (a finished march on the same grid and mask, e.g. an
    /// earlier result() of this marcher): values, labels and sources copied, every reached node
    /// settled, queue empty. O(grid). Throws InputError when the grid sizes differ.
    void restore(const FastMarchResult& result);

    /// The criterion that holds now (Exhausted when the heap is empty).
    StopReason stopReason() const;
    const core::Grid2<double>& distance() const;
    const core::Grid2<std::int32_t>& labels() const;
    const std::vector<Source>& sources() const;
    const StencilField& stencils() const;
    const core::MetricField& metric() const;
    /// Nodes accepted since init() (re-acceptances count).
    std::size_t acceptedCount() const;
    std::size_t acceptedInPropagation() const;
    /// Nodes whose value decreased in the current propagation.
    std::size_t touchedInPropagation() const;
    /// Bytes of the marcher's own data (stencils, values, labels, states, queue); the metric not included.
    std::size_t memoryBytes() const;

    /// Copies the state into a result.
    FastMarchResult result() const;
    /// Moves the distance and label grids out; the marcher must be init()'ed before reuse.
    FastMarchResult takeResult();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// One-shot fast marching from a set of sources (all propagating together).
FastMarchResult fastMarch(const core::MetricField& metric, const std::vector<Source>& sources,
                          const FastMarchOptions& options = {}, const core::Grid2<std::uint8_t>* mask = nullptr);

}  // namespace riemesh::fastmarch
