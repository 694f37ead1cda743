#pragma once
/// \file geodesic_lloyd.hpp
/// Geodesic Lloyd iterations: centroidal Riemannian Voronoi tessellations (docs/design.md 2.5).
///
/// Energy E = sum_i integral over V_i of d_M(x_i, y)^2 dA_M(y), evaluated on the canvas from
/// one multi-source fast marching: E = sum over inside nodes y of U(y)^2 sqrt(det M(y)) h^2
/// (h = canvas spacing; dA_M is the Riemannian area element, so cells of equal metric size
/// are optimal, as a unit mesh wants). The Voronoi cells V_i are the fast-marching labels.
///
/// One iteration (step()):
/// 1. For each cell, the *geodesic centre* is approximated in the tangent plane: minimising
///    sum over y in V_i of w(y) (y - x)^T M(y) (y - x) gives
///    x* = (sum w M(y))^{-1} sum w M(y) y (the metric-weighted centroid; for a constant metric
///    the centroid of the cell, where d_M(x, y)^2 = (y - x)^T M (y - x) exactly).
/// 2. Constraints: Corner points (and `fixed` points, e.g. protecting points of small angles)
///    stay; Segment points minimise the same quadratic along their segment, clamped between
///    the midpoints to their neighbours on that segment, so the order along the boundary is
///    kept; interior points whose target leaves the domain keep their place.
/// 3. Line search: with the move x -> x + alpha (x* - x), alpha = 1, 1/2, 1/4, ...
///    (`maxBacktracks` halvings), fast-march the moved sites and accept the first alpha whose
///    energy does not exceed the current one. If none does, the sites stay and the run stops
///    (NoDescent). Hence the recorded energies never increase.
/// Local re-marching (LloydOptions::localUpdates): a trial re-marches only the cells of the
/// points that moved and of their neighbours (cells sharing a canvas edge or corner, read from
/// the labels), seeded from the unchanged values around them (FastMarcher::reopen()); the
/// margin of one cell keeps every value outside the region independent of the old values
/// inside it, so the field equals a full march's (to rounding; tested). A rejected trial
/// restores the accepted field.
/// Stops: Converged (relative decrease below `relativeTolerance`), MaxIterations, NoDescent.

#include "riemesh/core/domain.hpp"
#include "riemesh/refine/boundary_sampling.hpp"
#include "riemesh/refine/domain_canvas.hpp"

#include <cstddef>
#include <memory>
#include <vector>

namespace riemesh::refine {

/// Why Lloyd stopped.
enum class LloydStop {
    NotStarted,     ///< init() not called
    Running,        ///< no criterion holds yet
    Converged,      ///< relative energy decrease below the tolerance
    MaxIterations,  ///< the iteration budget ran out
    NoDescent,      ///< no step length decreased the energy
};

/// Name of a stop reason ("converged", ...).
const char* toString(LloydStop s);

struct LloydOptions {
    int maxIterations = 10;           ///< iteration budget (iterations)
    double relativeTolerance = 1e-4;  ///< converged when (E_old - E_new) <= this x E_old (unitless)
    int maxBacktracks = 4;            ///< step halvings per iteration
    /// A point whose step would move it by at most this many canvas spacings stays (physical
    /// length / spacing; 0 = every point moves). Sites that stay keep their cells as they are.
    double minMove = 0;
    /// Re-march only the cells of the points that moved and the cells next to them (see the
    /// file comment); false = one full march per trial.
    bool localUpdates = true;
    /// With localUpdates, a full march instead when the cells to re-march hold more than this
    /// share of the canvas nodes (unitless, in [0, 1]).
    double maxLocalShare = 0.7;
};

struct LloydResult {
    std::vector<MeshPoint> points;   ///< the moved points (same order and kinds as the input)
    std::vector<double> energy;      ///< energy[0] at the start, then after each accepted iteration (metric length^4)
    std::vector<double> stepLength;  ///< alpha accepted at each iteration
    LloydStop stop = LloydStop::NotStarted;
    int iterations = 0;  ///< iterations run (accepted or not)
    /// Canvas nodes re-marched over all trials, the initial march included (a full march
    /// counts every node of the mask).
    std::size_t remarchedNodes = 0;
};

/// Step-wise geodesic Lloyd.
///
/// Step-wise contract (the same for every step-wise class): init() starts or restarts; step()
/// before init() throws std::logic_error; done() is false before init(); run() calls init()
/// when it has not been called, then step() until done().
class GeodesicLloyd {
public:
    /// `domain` and `canvas` must outlive the object. `fixed` (empty or one flag per point)
    /// pins points in addition to the corners. Throws InputError for bad options or a point
    /// outside the canvas mask.
    GeodesicLloyd(const core::Domain& domain, const DomainCanvas& canvas, std::vector<MeshPoint> points,
                  LloydOptions options = {}, std::vector<char> fixed = {});
    ~GeodesicLloyd();
    GeodesicLloyd(GeodesicLloyd&&) noexcept;
    GeodesicLloyd& operator=(GeodesicLloyd&&) noexcept;

    /// Back to the input points; computes the starting energy.
    void init();
    /// One iteration; false (nothing done) when done().
    bool step();
    bool done() const;
    /// init() if needed, then step() until done().
    LloydStop run();

    LloydStop stopReason() const;
    const std::vector<MeshPoint>& points() const;
    /// Energy history (see LloydResult::energy).
    const std::vector<double>& energy() const;
    LloydResult result() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// One-shot geodesic Lloyd.
LloydResult geodesicLloyd(const core::Domain& domain, const DomainCanvas& canvas, const std::vector<MeshPoint>& points,
                          const LloydOptions& options = {}, const std::vector<char>& fixed = {});

/// Energy of a point set on the canvas (see the file comment), metric length^4.
double lloydEnergy(const DomainCanvas& canvas, const std::vector<MeshPoint>& points);

}  // namespace riemesh::refine
