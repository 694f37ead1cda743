#pragma once
/// \file data_dependent.hpp
/// Data-dependent improvement of an image triangulation: error-driven vertex insertion and
/// edge flips that reduce the L2 error, alternated with least-squares refits.
///
/// 1. Fit the vertex values (least squares unless options.fit says otherwise).
/// 2. Insertion (optional, `insertVertices` > 0), in batches: the triangles with the largest
///    squared error each get a new vertex at their worst pixel centre (strictly inside, so the
///    triangle splits into three; the new vertex takes the pixel's value), then the edges around
///    the new vertices are flipped where that lowers the error, then the values are refitted.
/// 3. Flip rounds: every interior edge whose flip (quad convex, no sliver below
///    `minDoubleAreaPx2`) lowers the squared error of its two triangles by more than
///    `minGain` (vertex values fixed) is flipped, flipped edges requeue their neighbours; then the
///    values are refitted. Stops when a round flips nothing or after `flipRounds` rounds.
/// 4. Relocation passes (optional, `relocationPasses` > 0): every vertex in turn takes a step down
///    the gradient of its star's squared error (its own values re-optimised in closed form, or
///    with the interpolating fit resampled from the image at the new position; a
///    step of at most `relocationStepPx`, halved twice if it does not gain), corners fixed, side
///    vertices sliding along their side, no star triangle below `minDoubleAreaPx2`; then the
///    edges of the triangles with a moved corner are swept for gaining flips and the values
///    refitted. A vertex is tried again in the next pass only when it or a neighbour moved.
/// Boundary edges are never flipped and boundary vertices never leave their side, so a mesh that
/// covers the pixel rectangle keeps covering it.

#include "riemesh/core/trimesh.hpp"
#include "riemesh/imaging/approximation.hpp"
#include "riemesh/imaging/image_values.hpp"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace riemesh::imaging {

struct DataDependentOptions {
    FitOptions fit;                           ///< how values are fitted after each batch / round
    int flipRounds = 4;                       ///< flip sweeps (each followed by a refit); 0 = no flips
    std::size_t maxFlipsPerRound = 1u << 22;  ///< safety cap on flips in one sweep
    double minGain = 1e-3;              ///< smallest accepted error decrease per flip, grey levels^2 summed over pixels
    double minDoubleAreaPx2 = 0.05;     ///< smallest twice-area of a triangle a flip or split may create, pixels^2
    std::size_t insertVertices = 0;     ///< vertices to add by error-driven insertion
    double insertBatchFraction = 0.15;  ///< batch size as a fraction of the current vertex count
    int relocationPasses = 0;           ///< vertex relocation passes after the flips; 0 = vertices never move
    double relocationStepPx = 1.0;      ///< largest relocation step, pixels
    int threads = 1;                    ///< threads for the per-triangle bookkeeping (0 = all cores); same result
    /// Called as each step starts ("insertion 1234 vertices", "flip round 2", "relocation pass 3");
    /// may be empty.
    std::function<void(const std::string&)> progress;
};

enum class DataDependentStop {
    Converged,   ///< the last flip round flipped nothing
    RoundLimit,  ///< flipRounds rounds were run
    NoFlips,     ///< flipRounds = 0
};

struct DataDependentResult {
    core::TriMesh mesh;        ///< improved mesh; attributes = fitted values (channels per vertex)
    PixelMap map;              ///< the improved mesh's pixels (for rendering it)
    FitResult fit;             ///< final values and error
    std::size_t flips = 0;     ///< accepted flips, all rounds and batches
    std::size_t inserted = 0;  ///< vertices inserted
    std::size_t moves = 0;     ///< accepted vertex relocations, all passes
    std::vector<double>
        mseHistory;  ///< MSE after the initial fit, each insertion batch, flip round and relocation pass
    DataDependentStop stop = DataDependentStop::NoFlips;
};

/// Improves `mesh` (valid, counter-clockwise, covering the pixel rectangle of `image`).
/// Throws core::InputError when the mesh is invalid.
DataDependentResult improveForImage(const core::TriMesh& mesh, const ImageValues& image,
                                    const DataDependentOptions& options = {});

}  // namespace riemesh::imaging
