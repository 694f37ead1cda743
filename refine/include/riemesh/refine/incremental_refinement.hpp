#pragma once
/// \file incremental_refinement.hpp
/// Incremental Delaunay refinement of a planar domain in a constant metric M0 (the Euclidean
/// plane when M0 = I), in one constrained Delaunay triangulation kept across the whole run
/// (docs/design.md, "Incremental refinement").
///
/// A constant metric is the Euclidean plane after the linear map A = M0^{1/2} (det A > 0 keeps
/// orientations): all the geometry below is Euclidean in mapped coordinates, lengths are
/// metric lengths, and no canvas is needed.
///
/// The algorithm is Ruppert's, with Shewchuk's refinements ("Delaunay refinement algorithms for
/// triangular mesh generation", Computational Geometry 22, 2002) and Ungor's off-centres
/// ("Off-centers: a new type of Steiner points for computing size-optimal quality-guaranteed
/// Delaunay triangulations", LATIN 2004):
/// 1. The input vertices and segments go into a CGAL Constrained_Delaunay_triangulation_2
///    (exact predicates, inexact constructions); every triangle gets the domain face it lies in
///    (core::Domain's rules: holes, outside, regions).
/// 2. Encroached subsegments (a vertex of a domain triangle next to the subsegment strictly
///    inside its diametral circle) are split first, always. A subsegment with an end at an input
///    vertex where its segment makes an angle below 90 degrees with another one is split on the
///    concentric shells of that vertex (at the power of two nearest its middle, the two parts
///    within 1:2), otherwise at its middle.
/// 3. Bad triangles wait in a priority queue, worst first by max(rho / rho*, R / U*, longest /
///    maxEdgeLength, area / max area). A triangle is bad when it breaks the size bounds (always),
///    or when rho > rho* unless it has a corner at a small-angle apex. Its Steiner point is the
///    circumcentre, or the off-centre (on the bisector of the shortest edge, at the distance that
///    makes the triangle on that edge meet the angle bound with a 5 % margin) when that is nearer
///    to the shortest edge. A Steiner point beyond a constrained edge seen from the triangle, or
///    inside the diametral circle of a subsegment on the boundary of its cavity, is rejected:
///    those subsegments are split instead and the triangle is tried again.
/// 4. Small input angles (below smallAngleDeg, 60 degrees, in M0): a subsegment from an apex
///    that is no longer (within 0.1 %) than the other subsegments from that apex on the segments
///    of its small angles is balanced, and is not split for the angle bound (neither when a vertex
///    encroaches it nor when a Steiner point of a triangle that only breaks the angle bound does;
///    that point is then inserted): splitting it would only make things worse, a cascade of
///    splits toward the apex. Triangles that break a size bound split any subsegment, so the size
///    bound holds near small angles too. Triangles with a corner at a small-angle apex are *next
///    to a small angle* (IncrementalRefinementResult::nearSmallAngle), the only ones exempt from
///    the angle bound.
/// Guarantee when the run stops with QualityReached: every triangle meets the size bounds, every
/// triangle not next to a small angle has rho <= rho* (Euclidean min angle >= asin(1 / (2 rho*)))
/// in M0, every segment is a union of mesh edges and every triangle lies inside the domain,
/// counter-clockwise. Termination near small angles is observed, not proved: the point budget
/// stops a run that would not end.
///
/// Varying metric (IncrementalRefinementOptions::field): the same run, with the CDT built in the
/// map A = Mbar^{1/2} of the field's mean tensor Mbar, and every figure measured in the metric:
/// each point caches the field's tensor at it once, when it is inserted; a triangle is measured
/// (rho, circumradius, longest edge, Steiner point: circumcentre or off-centre) in the mean T of
/// its three corner tensors, where the constant-metric formulas are exact after the map by the
/// Cholesky factor of T; a vertex encroaches a subsegment when it lies inside the subsegment's
/// diametral ellipse in the mean of its two end tensors; a subsegment splits at its metric
/// middle (the length density interpolated linearly between its ends) or on the shells. The CDT
/// is Delaunay in Mbar, not in the local metric, so a Steiner point can land next to a vertex
/// that T does not see from the triangle: when a cavity vertex lies nearer to it (in T) than half
/// its distance to the triangle's corners, the triangle's longest edge is split at its middle
/// instead (IncrementalRefinementStats::edgeSplits). After the refinement, Lawson flips toward
/// the metric Delaunay criterion (conforming_triangulation.hpp's, in the mean of the four vertex
/// tensors) give the output its connectivity. The guarantee above then holds in each
/// triangle's T at the time it was last measured, before the flips; flips only replace a pair of
/// triangles by a pair that is Delaunay in their metric.

#include "riemesh/core/domain.hpp"
#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/tensor.hpp"
#include "riemesh/core/trimesh.hpp"
#include "riemesh/refine/boundary_sampling.hpp"
#include "riemesh/refine/delaunay_refinement.hpp"

#include <cstddef>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

namespace riemesh::refine {

struct IncrementalRefinementOptions {
    /// rho*: largest circumradius / shortest-edge ratio in M0 (Euclidean 1 / (2 sin theta_min)).
    double maxRadiusEdge = std::numbers::sqrt2;
    /// U*: largest circumradius, metric length units (+inf = no size bound).
    double maxCircumradius = std::numeric_limits<double>::infinity();
    /// Longest edge bound, metric length units (+inf = none).
    double maxEdgeLength = std::numeric_limits<double>::infinity();
    /// Per domain face (core::Domain::faces()): its own U*, metric length units (<= 0: none).
    std::vector<double> faceMaxCircumradius;
    /// Per domain face: largest triangle area, physical units^2 (<= 0: none).
    std::vector<double> faceMaxArea;
    /// The constant metric M0 (SPD; identity = Euclidean); ignored when `field` is set.
    core::Tensor2 metric = core::Tensor2::identity();
    /// A varying metric (nullptr: the constant `metric`; see the file comment). Must cover the
    /// domain (refine::requireMetricCovers) and outlive the call.
    const core::MetricField* field = nullptr;
    /// With a field: cap on the output's metric Delaunay flips, per triangle (flips).
    double maxFlipsPerTriangle = 20;
    std::size_t maxPoints = 5'000'000;  ///< point budget (points)
    bool offCentres = true;             ///< Ungor's off-centres (false: circumcentres only)
    double smallAngleDeg = 60;          ///< input angles below this are small (degrees, in M0)
    double shellAngleDeg = 90;          ///< segments meeting below this are split on concentric shells (degrees)
    /// Called with the point count and the triangle count of the triangulation (the whole
    /// convex hull, holes included) every `progressEvery` points; empty = never.
    std::function<void(std::size_t points, std::size_t triangles)> progress;
    std::size_t progressEvery = 1 << 16;  ///< points between progress calls (> 0)
};

struct IncrementalRefinementStats {
    std::size_t segmentSplits = 0;    ///< subsegment splits (encroachment and rejected points)
    std::size_t steinerPoints = 0;    ///< interior Steiner points inserted
    std::size_t offCentres = 0;       ///< ... of which off-centres
    std::size_t rejected = 0;         ///< Steiner points rejected (encroaching, or beyond a constraint)
    std::size_t exemptTriangles = 0;  ///< output triangles above rho* with a corner at a small-angle apex
    std::size_t skipped = 0;          ///< Steiner points that fell on an existing vertex (dropped)
    std::size_t queuePeak = 0;        ///< largest bad-triangle queue (entries)
    std::size_t edgeSplits = 0;       ///< with a field: Steiner points replaced by a longest-edge middle
    std::size_t flips = 0;            ///< with a field: metric Delaunay flips of the output
    std::size_t walks = 0;            ///< straight walks toward a Steiner point
    std::size_t walkSteps = 0;        ///< faces crossed by those walks (the cost of point location)
};

struct IncrementalRefinementResult {
    /// The points (index = mesh vertex index; input vertices first, index = vertex index).
    std::vector<MeshPoint> points;
    /// CCW triangles inside the domain, constrained edges = the subsegments with their segment's
    /// marker (1 when it has none), vertex markers and regional triangle attributes as
    /// conformingTriangulation() gives them.
    core::TriMesh mesh;
    std::vector<int> triangleFaces;    ///< domain face of each triangle
    std::vector<char> nearSmallAngle;  ///< per triangle: next to a small angle (see the file comment)
    RefinementStop stop = RefinementStop::NotStarted;
    IncrementalRefinementStats stats;
};

/// Refines `domain` (see the file comment). Throws InputError for bad options (rho* below
/// radiusEdgeForMinAngle(kMaxMinAngleDeg), U* <= 0, metric not SPD, budget < 3). Stops with
/// PointBudget when maxPoints is reached (the result then holds the mesh so far).
IncrementalRefinementResult refineIncrementally(const core::Domain& domain,
                                                const IncrementalRefinementOptions& options = {});

}  // namespace riemesh::refine
