#pragma once
/// \file mesh_topology.hpp
/// An editable half-edge view of a core::TriMesh for mesh optimisation (docs/design.md 2.7).
///
/// Half-edge h = 3 t + k of triangle t runs from corner k to corner k+1 (counter-clockwise);
/// twin(h) is the opposite half-edge of the neighbouring triangle, -1 on the boundary.
/// Deleted triangles keep their slots (reused by later splits) until toTriMesh() compacts
/// them. Vertex slots are stable: input vertex v is slot v until renumberSpatially() (which
/// returns the old-to-new map), a deleted vertex's slot is never reused and new vertices take
/// new slots, so toTriMesh(vertexMap) gives the map from the slots to the compacted output.
///
/// Constraints (boundary conformity):
/// - a *constrained* edge is a boundary edge (one triangle) or an edge listed in
///   TriMesh::edges (a feature or boundary segment, with its marker);
/// - constrained edges form *curves*, reference polylines of the input's positions,
///   split at *corners*: vertices with other than two constrained edges, where the two
///   constrained edges have different markers, or where the curve turns by more than
///   TopologyOptions::cornerAngleDeg, and the vertices listed in
///   TopologyOptions::fixedVertices (e.g. a domain's input vertices, whatever their angle;
///   a listed vertex off every constraint, such as a domain's free point, is a corner too);
/// - corners never move and are never removed; a curve vertex only slides along its
///   curve (its position is always curve.at(s) for an arc-length parameter s); interior
///   vertices move freely. Constrained edges are never flipped.
///
/// Every editing operation keeps the mesh manifold and consistently oriented; the
/// geometric checks (no inverted triangle) are the caller's (see the optimisation steps).

#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/point.hpp"
#include "riemesh/core/trimesh.hpp"

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace riemesh::refine {

using core::Point2;

/// What a vertex may do.
enum class VertexKind : std::uint8_t {
    Interior,  ///< moves freely
    Curve,     ///< slides along its constraint curve
    Corner,    ///< never moves, never removed
};

struct TopologyOptions {
    double cornerAngleDeg = 30;  ///< turning angle of a constraint curve above which a vertex is a corner, degrees
    /// Vertices (indices into the input TriMesh) that are corners whatever their angle; a listed
    /// interior vertex is a corner too (it never moves and is never removed); out-of-range
    /// indices are ignored.
    std::vector<int> fixedVertices;
};

/// Reference polyline of one constraint curve (the input's positions), by arc length.
struct ConstraintCurve {
    std::vector<Point2> points;  ///< polyline vertices; a closed curve does not repeat its first point
    std::vector<double> arc;     ///< arc length at each point (arc[0] = 0), physical units
    double totalLength = 0;      ///< physical length of the whole curve
    bool closed = false;         ///< a loop without corners (parameters wrap modulo totalLength)

    /// Point at arc length s (wrapped for closed curves, clamped to [0, totalLength] otherwise).
    Point2 at(double s) const;
    /// Unit tangent (direction of increasing s) at arc length s.
    Point2 tangent(double s) const;
};

/// A constrained edge: marker and the curve parameters of its two ends.
struct ConstraintInfo {
    int marker = 0;       ///< TriMesh::edges marker (0 for a boundary edge the input did not list)
    int curve = -1;       ///< index into HalfEdgeMesh::curves()
    double sLow = 0;      ///< curve parameter at the smaller vertex index
    double sHigh = 0;     ///< curve parameter at the larger vertex index (unwrapped: |sHigh - sLow| = arc between)
    bool listed = false;  ///< the input listed it in TriMesh::edges (written back by toTriMesh)
};

class HalfEdgeMesh {
public:
    /// Builds the half-edge structure. The mesh must pass core::validateMesh (unreferenced
    /// vertices allowed); throws core::InputError for vertices whose triangles form more than
    /// one fan (non-manifold vertices) and for constrained edges that no triangle uses.
    explicit HalfEdgeMesh(const core::TriMesh& mesh, const TopologyOptions& options = {});

    /// The current mesh, compacted (deleted slots removed, indices renumbered); constrained
    /// edges the input listed are written back (split ones as their pieces).
    core::TriMesh toTriMesh() const;
    /// The same, and vertexMap[slot] = the slot's index in the result (-1 for deleted or
    /// unreferenced vertices), for every vertex slot; its first n entries map the n input
    /// vertices.
    core::TriMesh toTriMesh(std::vector<int>& vertexMap) const;

    // --- sizes and liveness ---
    int vertexSlots() const { return int(pos_.size()); }
    int triangleSlots() const { return int(tri_.size()); }
    bool triangleAlive(int t) const { return tri_[std::size_t(t)][0] >= 0; }
    bool vertexAlive(int v) const { return out_[std::size_t(v)] >= 0; }
    std::size_t liveTriangles() const { return tri_.size() - freeTris_.size(); }

    // --- geometry ---
    const Point2& position(int v) const { return pos_[std::size_t(v)]; }
    /// Moves a vertex; the caller keeps curve vertices on their curve (see slideOnCurve).
    void setPosition(int v, const Point2& p) { pos_[std::size_t(v)] = p; }
    const std::array<int, 3>& triangle(int t) const { return tri_[std::size_t(t)]; }
    /// Twice the signed area of triangle t.
    double doubleArea(int t) const;
    /// The tensor of `metric` at vertex v, looked up once per vertex position and cached: a vertex
    /// that moved (or a new one) is looked up again at its next use, another metric or
    /// forgetMetric() starts the cache afresh. The optimisation steps measure every triangle and
    /// edge from these (docs/design.md 2.7). The cache is mutable state: not for concurrent use.
    /// Returned by value: a later call may grow the cache (a new vertex) and move its entries.
    core::Tensor2 vertexMetric(int v, const core::MetricField& metric) const {
        if (&metric != cachedMetric_) forgetMetric(&metric);
        const std::size_t i = std::size_t(v);
        if (i >= metricCache_.size()) metricCache_.resize(pos_.size());
        CachedTensor& c = metricCache_[i];
        if (c.generation != metricGeneration_ || c.at != pos_[i]) c = {pos_[i], metric.at(pos_[i]), metricGeneration_};
        return c.tensor;
    }
    /// Metric length of the edge of half-edge h: core::integratedLength over `samples` pieces from
    /// its lower-numbered end, measured once per position of its two ends and cached like
    /// vertexMetric (an edge whose ends did not move is not measured again).
    double edgeLength(int h, const core::MetricField& metric, int samples) const;
    /// Drops every cached tensor and length in O(1) (the next uses go to `metric`). The caches
    /// are keyed by the metric's address and the vertex positions: a metric changed in place, or
    /// a new one built at the address of an old one, must be announced by this call.
    void forgetMetric(const core::MetricField* metric = nullptr) const {
        cachedMetric_ = metric;
        if (++metricGeneration_ == 0) metricCache_.clear(), lengthCache_.clear(), metricGeneration_ = 1;
    }

    // --- half-edges ---
    static int next(int h) { return h % 3 == 2 ? h - 2 : h + 1; }
    static int prev(int h) { return h % 3 == 0 ? h + 2 : h - 1; }
    int twin(int h) const { return twin_[std::size_t(h)]; }
    int origin(int h) const { return tri_[std::size_t(h / 3)][std::size_t(h % 3)]; }
    int target(int h) const { return origin(next(h)); }
    /// An outgoing half-edge of v; for a boundary vertex the one whose twin is -1 (the most
    /// clockwise), so that rotating counter-clockwise from it visits every triangle.
    int outgoing(int v) const { return out_[std::size_t(v)]; }
    /// Next outgoing half-edge counter-clockwise around origin(h), -1 past the boundary.
    int rotateCcw(int h) const { return twin(prev(h)); }
    /// Calls f(h) for every outgoing half-edge of v, counter-clockwise.
    template <class F>
    void forEachOutgoing(int v, F&& f) const {
        const int start = outgoing(v);
        int h = start;
        do {
            f(h);
            h = rotateCcw(h);
        } while (h >= 0 && h != start);
    }
    bool onBoundary(int v) const { return twin(outgoing(v)) < 0; }
    /// Number of edges at v.
    int valence(int v) const;
    /// The half-edge from a to b, or -1.
    int findHalfEdge(int a, int b) const;

    // --- constraints ---
    VertexKind kind(int v) const { return kind_[std::size_t(v)]; }
    /// Boundary edge or listed constrained edge.
    bool isConstrained(int h) const;
    /// Constraint data of edge (a, b), or nullptr when the edge is not constrained.
    const ConstraintInfo* constraint(int a, int b) const;
    const std::vector<ConstraintCurve>& curves() const { return curves_; }
    /// The two constrained edges' other ends of curve vertex v (first, second) and their
    /// parameters relative to v's: ds such that curve point v + ds is the neighbour.
    struct CurveNeighbours {
        int curve = -1;
        double s = 0;  ///< v's parameter (as stored on the first edge)
        int first = -1, second = -1;
        double dsFirst = 0, dsSecond = 0;  ///< signed arc length from v to each neighbour
    };
    CurveNeighbours curveNeighbours(int v) const;
    /// Moves curve vertex v by ds along its curve (updating both edges' parameters).
    void slideOnCurve(int v, double ds);

    // --- editing (topology only; callers check geometry first) ---
    /// Flips the interior, unconstrained edge of h; returns false (and does nothing) when it
    /// is constrained, on the boundary, or the flipped edge already exists.
    bool flip(int h);
    /// True when flip(h) is allowed topologically (see flip) and the quad is strictly convex.
    bool canFlip(int h) const;
    /// Splits the edge of h at p (on the curve at parameter midpoint for constrained edges;
    /// p is then ignored). Returns the new vertex. Attributes are interpolated linearly.
    int split(int h, const Point2& p);
    /// Where split(h, p) puts the new vertex: p for a free edge, the curve point for a constrained one.
    Point2 splitPoint(int h, const Point2& p) const;
    /// Collapses edge (a, b): removes a and keeps b at position p (a curve or corner b keeps
    /// its position and p is ignored). Returns false, doing nothing, when forbidden (see
    /// collapseAllowed) or when a and b are not joined by an edge.
    bool collapse(int a, int b, const Point2& p);
    /// Topological and constraint test of collapse(a, b): a not a corner; a curve vertex a only
    /// along its constrained edge; no unconstrained edge between two constrained vertices;
    /// the link condition (the common neighbours of a and b are the apexes of edge ab); no
    /// apex joined to both a and b by constrained edges; the mesh keeps at least three triangles.
    bool collapseAllowed(int a, int b) const;
    /// Position the kept vertex takes in collapse(a, b, p).
    Point2 collapsePoint(int a, int b, const Point2& p) const;
    /// The vertices joined to v by an edge, counter-clockwise.
    std::vector<int> neighbourVertices(int v) const;

    // --- memory order ---
    /// Renumbers the live vertices in the order of a Hilbert curve through their positions and
    /// the live triangles by their first vertex in that order, dropping deleted slots, so that
    /// sweeps in slot order walk the mesh through space (neighbours share cache lines). The mesh
    /// stays the same: the same triangles (corner order kept), twins, constraints with their curve
    /// parameters, kinds, markers, attributes and cached metric values, only renumbered. Returns
    /// the new slot of every old vertex slot (-1 for a dropped one). Deterministic. This ends the
    /// slot stability described above: callers that carry vertex slots compose with the result.
    std::vector<int> renumberSpatially();

private:
    /// Cheap validity test (indices, orientation, sizes); false: let core::validateMesh explain.
    static bool quickCheck(const core::TriMesh& mesh);
    /// Matches half-edges; false when a directed edge appears twice (non-manifold).
    bool buildTwins();
    void buildConstraints(const core::TriMesh& mesh, const TopologyOptions& options);
    void classifyVertices(const TopologyOptions& options);
    void buildCurves();
    void refreshHandle(int v, int h);
    int newTriangle();
    int newVertex(const Point2& p, int a, int b, double w);
    void retriangulate(const std::vector<int>& oldTris, const std::vector<std::array<int, 3>>& newTris, int renameFrom,
                       int renameTo);
    static std::uint64_t key(int a, int b);

    /// A cached vertex tensor: valid while generation matches and the vertex is still at `at`.
    struct CachedTensor {
        Point2 at;
        core::Tensor2 tensor;
        unsigned generation = 0;
    };

    std::vector<Point2> pos_;
    /// A cached edge length: valid while generation and samples match and the ends are still at a, b.
    struct CachedLength {
        Point2 a, b;
        double length = 0;
        int samples = 0;
        unsigned generation = 0;
    };
    mutable std::vector<CachedTensor> metricCache_;
    mutable std::vector<CachedLength> lengthCache_;  ///< per half-edge slot (the smaller of the pair)
    mutable const core::MetricField* cachedMetric_ = nullptr;
    mutable unsigned metricGeneration_ = 1;
    std::vector<std::array<int, 3>> tri_;
    std::vector<int> twin_;
    std::vector<int> out_;  ///< per vertex: outgoing half-edge, -1 when deleted/unreferenced
    std::vector<VertexKind> kind_;
    std::vector<int> freeTris_;
    std::unordered_map<std::uint64_t, ConstraintInfo> constraints_;
    std::vector<ConstraintCurve> curves_;
    int attributeCount_ = 0;
    std::vector<double> attributes_;
    std::vector<int> vertexMarkers_;
};

}  // namespace riemesh::refine
