#include "riemesh/imaging/data_dependent.hpp"

#include "parallel.hpp"
#include "pixel_mesh.hpp"

#include <algorithm>
#include <numeric>

namespace riemesh::imaging {

namespace {

/// One insertion batch: splits the `count` worst triangles at their worst pixels; returns the
/// number of vertices inserted and flips made.
std::pair<std::size_t, std::size_t> insertBatch(detail::PixelMesh& pm, std::size_t count,
                                                const DataDependentOptions& o) {
    const int n = pm.triangleCount();
    std::vector<double> err(static_cast<std::size_t>(n));
    for (int t = 0; t < n; ++t) err[std::size_t(t)] = pm.triangleError(t);
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    const auto worse = [&](int a, int b) { return err[std::size_t(a)] > err[std::size_t(b)]; };
    // The worst 2 count triangles first (spare ones for triangles without an interior pixel);
    // when they do not give `count` splits, the rest in order of error.
    const std::size_t take = std::min<std::size_t>(order.size(), count * 2);
    std::partial_sort(order.begin(), order.begin() + long(take), order.end(), worse);
    std::size_t inserted = 0;
    std::vector<std::array<int, 2>> queue;
    for (std::size_t i = 0; i < order.size() && inserted < count; ++i) {
        if (i == take) std::sort(order.begin() + long(take), order.end(), worse);
        const int t = order[i];
        const long p = pm.worstInteriorPixel(t, o.minDoubleAreaPx2);
        if (p < 0) continue;
        pm.splitAtPixel(t, p);
        ++inserted;
        for (int s : pm.lastSplit())
            for (int k = 0; k < 3; ++k) queue.push_back({s, k});
    }
    const std::size_t flips = pm.flipSweep(std::move(queue), o.minGain, o.minDoubleAreaPx2, o.maxFlipsPerRound);
    return {inserted, flips};
}

}  // namespace

DataDependentResult improveForImage(const core::TriMesh& mesh, const ImageValues& image,
                                    const DataDependentOptions& o) {
    core::validateMesh(mesh, "image mesh");
    DataDependentResult r;
    detail::PixelMesh pm = [&] {  // the pixel map only while the pixel lists are built (it is large)
        std::vector<double> interpolated(mesh.vertices.size() * std::size_t(image.channels));
        for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
            for (int k = 0; k < image.channels; ++k)
                interpolated[v * std::size_t(image.channels) + std::size_t(k)] =
                    sampleBilinear(image, mesh.vertices[v].x(), mesh.vertices[v].y(), k);
        return detail::PixelMesh(mesh, rasterizeMesh(mesh, image.width, image.height), image, std::move(interpolated),
                                 detail::resolveThreads(o.threads));
    }();
    // passes by index walk the image in space (the sampled and the inserted vertices come scattered)
    pm.reorder();
    r.mseHistory.push_back(pm.refit(o.fit));
    while (r.inserted < o.insertVertices) {
        const std::size_t want =
            std::min(o.insertVertices - r.inserted,
                     std::max<std::size_t>(1, std::size_t(o.insertBatchFraction * pm.vertexCount())));
        if (o.progress) o.progress("insertion " + std::to_string(pm.vertexCount()) + " vertices");
        const auto [added, flips] = insertBatch(pm, want, o);
        r.inserted += added;
        r.flips += flips;
        r.mseHistory.push_back(pm.refit(o.fit, true));
        if (added == 0) break;
        pm.reorder();
    }
    r.stop = o.flipRounds > 0 ? DataDependentStop::RoundLimit : DataDependentStop::NoFlips;
    // After the first round, only edges near the last round's flips are tried again.
    std::vector<char> flipped;
    for (int round = 0; round < o.flipRounds; ++round) {
        if (o.progress) o.progress("flip round " + std::to_string(round + 1));
        auto edges = round == 0 ? pm.interiorEdges() : pm.edgesNear(flipped);
        flipped.assign(std::size_t(pm.vertexCount()), 0);
        pm.setFlipMarks(&flipped);
        const std::size_t flips = pm.flipSweep(std::move(edges), o.minGain, o.minDoubleAreaPx2, o.maxFlipsPerRound);
        pm.setFlipMarks(nullptr);
        r.flips += flips;
        if (flips == 0) {
            r.stop = DataDependentStop::Converged;
            break;
        }
        r.mseHistory.push_back(pm.refit(o.fit, true));
    }
    const bool interpolate = o.fit.method == FitMethod::Interpolate;
    // A vertex is tried again only when it or a neighbour moved in the previous pass.
    std::vector<char> active(std::size_t(pm.vertexCount()), 1), next, moved;
    for (int pass = 0; pass < o.relocationPasses; ++pass) {
        if (o.progress) o.progress("relocation pass " + std::to_string(pass + 1));
        pm.buildStars();
        next.assign(active.size(), 0);
        moved.assign(active.size(), 0);
        for (int v = 0; v < pm.vertexCount(); ++v)
            if (active[std::size_t(v)] &&
                pm.relocateVertex(v, o.relocationStepPx, o.minGain, o.minDoubleAreaPx2, interpolate) > 0) {
                ++r.moves;
                pm.markStar(v, next);
                moved[std::size_t(v)] = 1;
            }
        // the flips that a move can have made gaining are on the edges of the triangles it changed
        r.flips += pm.flipSweep(pm.edgesNear(moved), o.minGain, o.minDoubleAreaPx2, o.maxFlipsPerRound);
        active.swap(next);
        r.mseHistory.push_back(pm.refit(o.fit, true));
    }
    // the refits between the steps were rough: the final values are the exact fit
    if (r.mseHistory.size() > 1) r.mseHistory.back() = pm.refit(o.fit);
    pm.restoreOrder();
    r.mesh = pm.toTriMesh();
    r.map = pm.toPixelMap();
    r.fit.channels = image.channels;
    r.fit.values = pm.values();
    r.fit.pixels = pm.coveredPixels();
    r.fit.mse = r.fit.pixels ? pm.totalError() / double(r.fit.pixels * std::size_t(image.channels)) : 0.0;
    return r;
}

}  // namespace riemesh::imaging
