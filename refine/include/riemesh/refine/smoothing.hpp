#pragma once
/// \file smoothing.hpp
/// ODT and CPT vertex smoothing, isotropic or in a metric (docs/design.md 2.7; Chen, IMR 2004).
///
/// Each triangle T is measured under one tensor M_T, the mean of its corners' tensors (the metric
/// interpolated linearly over T, at its centroid; each vertex's tensor is looked up once per
/// position and cached in the mesh, HalfEdgeMesh::vertexMetric; identity without a metric);
/// |T|_M = |T| sqrt(det M_T) is its area and |e|_M its edge lengths in M_T.
///
/// - **ODT** (optimal Delaunay triangulation, Chen 2004): the energy is the L1 error of the
///   piecewise-linear interpolant of u(x) = |x|^2_M, which per triangle is
///   E_T = |T|_M (|e1|^2_M + |e2|^2_M + |e3|^2_M) / 12. With fixed connectivity, the
///   position of an interior vertex that minimises the energy of its star is the
///   area-weighted average of the (metric) circumcentres of its triangles; the smoother moves
///   each vertex there (Gauss-Seidel).
/// - **CPT** (centroidal patch triangulation): the energy is sum over vertices i of
///   integral over the star of i of |x - p_i|^2_M dx; triangle by triangle this is
///   E_T = 5 |T|_M (sum |e|^2_M) / 12 (five times the ODT energy: the identity
///   sum_{v in T} int_T |x - p_v|^2 = |T| sum|e|^2 (1/12 + 1/3)). The smoother moves each vertex
///   to the area-weighted average of its triangles' centroids.
///
/// Every move is guarded: a move that would invert a triangle of the star, raise the star's
/// energy, or take a star triangle's quality below the floor (SmoothingOptions::minQuality, the
/// local energy decrease can flatten a triangle against a long fixed edge) is halved (up to
/// maxBacktracks times) and dropped if it still fails, so the energy never increases and no
/// triangle is ever inverted. Corners never move; curve vertices
/// (boundary and feature curves) only slide along their curve (the tangential part of the
/// move); see mesh_topology.hpp.

#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/trimesh.hpp"
#include "riemesh/refine/mesh_topology.hpp"
#include "riemesh/refine/optimize_stop.hpp"

#include <cstddef>
#include <string_view>
#include <vector>

namespace riemesh::refine {

enum class SmoothingMethod {
    Odt,  ///< area-weighted circumcentres
    Cpt,  ///< area-weighted centroids
};

/// "odt" or "cpt" (the spelling of the command line's --odt / --cpt and the Python module).
const char* toString(SmoothingMethod method);
/// The method named "odt" or "cpt"; throws core::InputError listing both otherwise.
SmoothingMethod parseSmoothingMethod(std::string_view name);

struct SmoothingOptions {
    SmoothingMethod method = SmoothingMethod::Odt;
    int maxIterations = 10;  ///< sweeps (the first over all vertices, see activeMove)
    /// Local work: after the first sweep, a vertex is visited only when, in the sweep before, it
    /// or a neighbour moved by more than this fraction of its shortest edge (Euclidean), or a flip
    /// changed its star; and the flips are tried only on the edges around the vertices that so
    /// moved. 0 = every vertex and every edge in every sweep. Unitless. (At 2 % the sweeps after
    /// the first visit far fewer vertices than at 0.1 %, for a final energy within a few tenths of
    /// a per mille of the full sweeps': docs/figures.md, "Active set in the ODT sweeps".)
    double activeMove = 0.02;
    /// Local start (Smoother::init(start)): the sweeps visit only the start vertices and those at
    /// most this many edges from them (the active set does not spread further); < 0 = no limit.
    int startRings = -1;
    /// Converged when a sweep lowers the energy by less than this fraction; 0 = never.
    double relativeTolerance = 1e-7;
    bool slideCurveVertices = true;  ///< let boundary / feature-curve vertices slide along their curve
    bool flips = true;      ///< after each sweep, flip the edges whose flip lowers the energy (metric Delaunay)
    int maxBacktracks = 5;  ///< halvings of a move that inverts a triangle or raises the energy
    /// Quality floor (q = 4 sqrt(3) |T|_M / sum |e|^2_M, unitless in [0, 1]): a move may not take the
    /// star's worst q below min(minQuality, its worst q before the move); 0 = no floor.
    double minQuality = 0.3;
    TopologyOptions topology;  ///< corner detection
};

struct SmoothingResult {
    OptimizeStop stop = OptimizeStop::MaxIterations;
    int iterations = 0;  ///< sweeps done
    /// energies[0] before the first sweep, energies[i] after sweep i (metric area x metric length^2;
    /// energies[0] measured, the later ones by adding up the change of each move and flip).
    std::vector<double> energies;
    std::size_t moves = 0;     ///< accepted vertex moves, all sweeps
    std::size_t rejected = 0;  ///< moves dropped (inversion or energy rise even after backtracking)
    std::size_t flips = 0;     ///< energy-lowering flips, all sweeps
    double lastMaxMove = 0;    ///< largest vertex displacement of the last sweep, physical units
    /// TriMesh overload: per input vertex, its index in the output (no vertex is removed, but the
    /// output drops unreferenced input vertices: -1). Empty from the HalfEdgeMesh form.
    std::vector<int> vertexMap;
};

/// ODT energy of triangle abc under the constant tensor m: |T|_M sum|e|^2_M / 12 (0 if inverted).
double odtTriangleEnergy(const Point2& a, const Point2& b, const Point2& c, const core::Tensor2& m);
/// CPT energy of triangle abc: sum over its corners v of int_T |x - v|^2_M dx = 5 odtTriangleEnergy.
double cptTriangleEnergy(const Point2& a, const Point2& b, const Point2& c, const core::Tensor2& m);
/// Circumcentre of abc in the constant metric m (equidistant from a, b, c in |.|_m);
/// the centroid when abc is degenerate.
Point2 metricCircumcentre(const Point2& a, const Point2& b, const Point2& c, const core::Tensor2& m);
/// Total energy of a mesh for the method (metric nullptr = Euclidean).
double smoothingEnergy(const HalfEdgeMesh& mesh, const core::MetricField* metric, SmoothingMethod method);
double smoothingEnergy(const core::TriMesh& mesh, const core::MetricField* metric, SmoothingMethod method);

/// Step-wise smoothing of a HalfEdgeMesh (which must outlive it).
///
/// Step-wise contract (the same for every step-wise class): init() starts or restarts; step()
/// before init() throws std::logic_error; done() is false before init(); run() calls init()
/// when it has not been called, then step() until done().
class Smoother {
public:
    Smoother(HalfEdgeMesh& mesh, const core::MetricField* metric, const SmoothingOptions& options = {});
    /// Measures the starting energy (run() calls it when needed).
    void init();
    /// Local start after an edit: like init(), but the first sweep visits only the vertices
    /// `start` lists and flips only the edges around them and around the vertices it moved.
    void init(const std::vector<int>& start);
    /// One sweep (vertex moves, then flips if enabled); returns false when already done.
    bool step();
    bool done() const { return done_; }
    /// init() if needed, then step() until done().
    const SmoothingResult& run();
    const SmoothingResult& result() const { return result_; }
    /// The vertices moved since init() and the four of every flipped quad (may repeat): every
    /// triangle the smoother changed has one of them as a corner (local checks after a run).
    const std::vector<int>& touchedVertices() const { return touched_; }

private:
    /// Moves vertex v (guarded); returns the displacement (0 when it did not move), its star's
    /// ODT energy change and the Euclidean length of its shortest edge.
    double moveVertex(int v, double& energyChange, double& shortestEdge);
    /// Flips the edge of h when that lowers the ODT energy: returns the (negative) change, 0
    /// when not flipped; a flip appends the quad's vertices to `changed`.
    double tryFlip(int h, std::vector<int>& changed);
    std::vector<char> active_;  ///< per vertex slot: visited in the next sweep
    std::vector<char> region_;  ///< per vertex slot: may be visited (empty: every vertex; startRings)
    std::vector<int> start_;    ///< init(start): the first sweep's vertices (empty: every vertex)
    std::vector<int> touched_;  ///< see touchedVertices()
    bool localStart_ = false;   ///< init(start) was called

    HalfEdgeMesh& mesh_;
    const core::MetricField* metric_;
    SmoothingOptions options_;
    SmoothingResult result_;
    bool initialised_ = false;
    bool done_ = false;
};

/// One-shot smoothing of a mesh in place (see Smoother). Throws core::InputError when the
/// mesh is invalid (core::validateMesh, unreferenced vertices allowed).
SmoothingResult smoothMesh(core::TriMesh& mesh, const core::MetricField* metric, const SmoothingOptions& options = {});

}  // namespace riemesh::refine
