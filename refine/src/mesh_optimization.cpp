#include "riemesh/refine/mesh_optimization.hpp"

#include "riemesh/core/enum_names.hpp"
#include "riemesh/core/error.hpp"

#include <chrono>
#include <ctime>
#include <cmath>
#include <stdexcept>
#include <string>

namespace riemesh::refine {

namespace {

constexpr core::EnumName<SmoothingMethod> kSmoothingNames[] = {{SmoothingMethod::Odt, "odt"},
                                                               {SmoothingMethod::Cpt, "cpt"}};
constexpr core::EnumName<FlipCriterion> kFlipNames[] = {{FlipCriterion::MetricDelaunay, "delaunay"},
                                                        {FlipCriterion::Valence, "valence"}};
constexpr core::EnumName<OptimizationStep> kStepNames[] = {{OptimizationStep::Remesh, "remesh"},
                                                           {OptimizationStep::Flips, "flips"},
                                                           {OptimizationStep::Smoothing, "smoothing"},
                                                           {OptimizationStep::Angles, "angles"}};

/// Throws InputError for options no step can run with (before the mesh is touched).
void checkOptions(const MeshOptimizationOptions& o) {
    if (!(o.remeshLength >= 0) || !std::isfinite(o.remeshLength))
        throw core::InputError("remeshing length must be >= 0 (0 = no remeshing), got " +
                               std::to_string(o.remeshLength));
    if (o.remeshLength > 0 && o.remeshRounds < 1)
        throw core::InputError("remeshing rounds must be >= 1, got " + std::to_string(o.remeshRounds));
    if (o.smoothingSweeps < 0)
        throw core::InputError("smoothing sweeps must be >= 0, got " + std::to_string(o.smoothingSweeps));
    if (o.angles &&
        !(o.angles->minDeg >= 0 && o.angles->minDeg < 60 && o.angles->maxDeg > 60 && o.angles->maxDeg <= 180))
        throw core::InputError("angle bounds must be MIN in [0, 60) and MAX in (60, 180] degrees, got " +
                               std::to_string(o.angles->minDeg) + ", " + std::to_string(o.angles->maxDeg));
    for (double l : o.coarseRemeshLengths)
        if (!(l > 0) || !std::isfinite(l))
            throw core::InputError("coarse remeshing lengths must be positive and finite, got " + std::to_string(l));
    if (!o.coarseRemeshLengths.empty() && o.coarseRemeshRounds < 1)
        throw core::InputError("coarse remeshing rounds must be >= 1, got " + std::to_string(o.coarseRemeshRounds));
    if (!(o.qualityTargetLength >= 0)) throw core::InputError("quality target length must be >= 0");
}

/// The slots of the input vertices in a HalfEdgeMesh that renumberSpatially() reorders before
/// each step (the sweeps then walk the mesh through space, not in the order the refinement or
/// the previous step created the vertices). Between remeshing rounds it does not pay: the
/// allocation of the new arrays costs more than the rounds gain.
struct SpatialOrder {
    HalfEdgeMesh& he;
    std::vector<int> inputSlot;  ///< per input vertex: its current slot, -1 once removed

    explicit SpatialOrder(HalfEdgeMesh& m) : he(m), inputSlot(std::size_t(m.vertexSlots())) {
        for (std::size_t v = 0; v < inputSlot.size(); ++v) inputSlot[v] = int(v);
    }
    void renumber() { inputSlot = composeVertexMaps(inputSlot, he.renumberSpatially()); }
};

/// Runs the requested steps on `he` in order, recording each.
void runSteps(SpatialOrder& order, const core::MetricField* metric, const MeshOptimizationOptions& o,
              MeshOptimizationResult& r) {
    HalfEdgeMesh& he = order.he;
    using Clock = std::chrono::steady_clock;
    auto timed = [&](OptimizationStep step, auto&& run) {
        if (o.progress) o.progress(step);
        const auto t0 = Clock::now();
        const std::clock_t c0 = std::clock();
        order.renumber();
        run();
        r.steps.push_back({step, std::chrono::duration<double>(Clock::now() - t0).count(),
                           double(std::clock() - c0) / CLOCKS_PER_SEC});
    };
    if (o.remeshLength > 0)
        timed(OptimizationStep::Remesh, [&] {
            RemeshOptions ro;
            ro.targetLength = o.remeshLength;
            ro.maxIterations = o.remeshRounds;
            ro.topology = o.topology;
            for (double coarse : o.coarseRemeshLengths) {
                RemeshOptions c = ro;
                c.targetLength = coarse;
                c.maxIterations = o.coarseRemeshRounds;
                r.coarseRemesh.push_back(Remesher(he, metric, c).run());
            }
            r.remesh = Remesher(he, metric, ro).run();
        });
    if (o.flips)
        timed(OptimizationStep::Flips, [&] {
            FlipOptions valence;
            valence.criterion = FlipCriterion::Valence;
            r.valenceFlips = flipEdges(he, metric, valence);
            r.delaunayFlips = flipEdges(he, metric, FlipOptions{});
        });
    if (o.smoothingSweeps > 0)
        timed(OptimizationStep::Smoothing, [&] {
            SmoothingOptions so;
            so.method = o.smoothing;
            so.maxIterations = o.smoothingSweeps;
            r.smoothing = Smoother(he, metric, so).run();
        });
    if (o.angles)
        timed(OptimizationStep::Angles, [&] {
            AngleBoundsOptions ao;
            ao.minAngleDeg = o.angles->minDeg;
            ao.maxAngleDeg = o.angles->maxDeg;
            r.angles = removeBadAngles(he, metric, ao);
        });
}

}  // namespace

const char* toString(SmoothingMethod method) { return core::nameOf(method, kSmoothingNames); }

SmoothingMethod parseSmoothingMethod(std::string_view name) {
    return core::parseName(name, kSmoothingNames, "smoothing method");
}

const char* toString(FlipCriterion criterion) { return core::nameOf(criterion, kFlipNames); }

FlipCriterion parseFlipCriterion(std::string_view name) { return core::parseName(name, kFlipNames, "flip criterion"); }

const char* toString(OptimizationStep step) { return core::nameOf(step, kStepNames); }

MeshOptimizationResult optimizeMesh(core::TriMesh& mesh, const core::MetricField* metric,
                                    const MeshOptimizationOptions& options) {
    checkOptions(options);
    core::QualityOptions qo;
    qo.targetLength = options.qualityTargetLength > 0 ? options.qualityTargetLength
                      : options.remeshLength > 0      ? options.remeshLength
                                                      : 1.0;
    MeshOptimizationResult r;
    HalfEdgeMesh he(mesh, options.topology);  // validates the mesh
    r.before = core::measureQuality(mesh, metric, qo);
    r.checkBefore = core::checkMesh(mesh);
    SpatialOrder order(he);
    runSteps(order, metric, options, r);
    std::vector<int> slotMap;
    core::TriMesh out = he.toTriMesh(slotMap);
    r.vertexMap = composeVertexMaps(order.inputSlot, slotMap);
    r.after = core::measureQuality(out, metric, qo);
    r.checkAfter = core::checkMesh(out);
    if (!r.checkAfter.ok()) throw std::runtime_error("the optimised mesh is invalid: " + r.checkAfter.summary());
    mesh = std::move(out);
    return r;
}

std::vector<int> composeVertexMaps(const std::vector<int>& first, const std::vector<int>& second) {
    std::vector<int> out(first.size(), -1);
    for (std::size_t v = 0; v < first.size(); ++v)
        if (first[v] >= 0 && std::size_t(first[v]) < second.size()) out[v] = second[std::size_t(first[v])];
    return out;
}

}  // namespace riemesh::refine
