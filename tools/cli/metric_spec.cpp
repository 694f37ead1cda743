#include "metric_spec.hpp"

#include "command.hpp"

#include "riemesh/core/metric_io.hpp"
#include "riemesh/core/npy.hpp"

#include <cmath>
#include <sstream>
#include <vector>

namespace riemesh::cli {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> parts;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, sep)) parts.push_back(item);
    if (!s.empty() && s.back() == sep) parts.emplace_back();
    return parts;
}

double number(const std::string& text, const std::string& what) {
    try {
        std::size_t used = 0;
        const double v = std::stod(text, &used);
        if (used == text.size() && std::isfinite(v)) return v;
    } catch (const std::exception&) {}
    throw UsageError(what + ": '" + text + "' is not a finite number");
}

std::vector<double> numbers(const std::string& text, std::size_t count, const std::string& what) {
    const auto parts = split(text, ',');
    if (parts.size() != count)
        throw UsageError(what + ": expected " + std::to_string(count) + " comma-separated numbers, got '" + text + "'");
    std::vector<double> v;
    for (const auto& p : parts) v.push_back(number(p, what));
    return v;
}

core::GridGeometry gridFrom(const std::string& size, const MetricArgs& args, const std::string& what) {
    const auto wh = split(size, 'x');
    if (wh.empty() || wh.size() > 2) throw UsageError(what + ": grid size must be W or WxH, got '" + size + "'");
    core::GridGeometry g;
    const double w = number(wh[0], what), h = wh.size() == 2 ? number(wh[1], what) : w;
    if (w != std::floor(w) || h != std::floor(h) || w < 2 || h < 2 || w > 1e5 || h > 1e5 || w * h > 4e8)
        throw UsageError(what + ": grid size must be whole numbers from 2 to 100000 (at most 4e8 nodes), got '" + size +
                         "'");
    g.width = int(w);
    g.height = int(h);
    g.origin = parsePoint(args.origin, "--origin");
    g.spacing = args.spacing;
    g.validate("--spacing");
    return g;
}

/// A field whose tensor at each node comes from `at(position)`.
template <class F>
core::MetricField fieldOf(const core::GridGeometry& g, F at) {
    core::Grid2<core::Tensor2> t(g);
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = at(g.position(i));
    return core::MetricField(std::move(t));
}

core::MetricField preset(const std::string& spec, const MetricArgs& args) {
    const auto parts = split(spec, ':');
    const std::string& kind = parts[0];
    const std::string what = "--metric " + spec;
    const auto need = [&](std::size_t n, const char* form) {
        if (parts.size() != n) throw UsageError(what + ": expected the form " + form);
    };
    if (kind == "euclidean") {
        need(2, "euclidean:WxH");
        return core::MetricField::euclidean(gridFrom(parts[1], args, what));
    }
    if (kind == "constant") {
        need(3, "constant:WxH:m11,m12,m22");
        const auto m = numbers(parts[2], 3, what);
        const core::Tensor2 t(m[0], m[1], m[2]);
        if (!t.isSPD()) throw UsageError(what + ": the tensor is not positive definite");
        return core::MetricField::constant(gridFrom(parts[1], args, what), t);
    }
    if (kind == "sizes") {
        need(3, "sizes:WxH:size1,size2,angleDeg");
        const auto v = numbers(parts[2], 3, what);
        if (!(v[0] > 0) || !(v[1] > 0)) throw UsageError(what + ": sizes must be positive");
        return core::MetricField::fromSizes(gridFrom(parts[1], args, what), v[0], v[1], v[2] * M_PI / 180);
    }
    if (kind == "rotating" || kind == "circular") {
        need(3, (kind + ":WxH:ratio").c_str());
        const double ratio = number(parts[2], what);
        if (!(ratio >= 1)) throw UsageError(what + ": the anisotropy ratio must be >= 1");
        const core::GridGeometry g = gridFrom(parts[1], args, what);
        const core::Point2 lo = g.minCorner(), hi = g.maxCorner(), mid = 0.5 * (lo + hi);
        const double l2 = ratio * ratio;
        if (kind == "rotating")
            return fieldOf(g, [&](const core::Point2& p) {
                return core::Tensor2::fromEigen(1, l2, M_PI * (p.x() - lo.x()) / (hi.x() - lo.x()));
            });
        return fieldOf(g, [&](const core::Point2& p) {
            const core::Point2 d = p - mid;
            return core::Tensor2::fromEigen(1, l2, std::atan2(d.y(), d.x()) + M_PI / 2);
        });
    }
    throw UsageError(what + ": unknown metric preset '" + kind +
                     "' (known: euclidean, constant, sizes, rotating, circular, or a .npy file)");
}

}  // namespace

core::Point2 parsePoint(const std::string& text, const std::string& what) {
    const auto v = numbers(text, 2, what);
    return {v[0], v[1]};
}

void addMetricOptions(CLI::App& cmd, MetricArgs& args, bool required) {
    auto* m = cmd.add_option("--metric", args.spec,
                             "FILE.npy (H x W x 3 tensors m11,m12,m22, or H x W scalar), a metric on a mesh "
                             "(FILE.sol with FILE.mesh, FILE.msh or FILE.node holding m11,m12,m22 per vertex) or a "
                             "preset: euclidean:WxH, constant:WxH:m11,m12,m22, sizes:WxH:size1,size2,angleDeg, "
                             "rotating:WxH:ratio, circular:WxH:ratio");
    if (required) m->required();
    cmd.add_option("--origin", args.origin, "physical position x,y of node [0,0] (default 0,0)");
    cmd.add_option("--spacing", args.spacing, "physical distance between grid nodes (default 1)");
    cmd.add_option("--scalar", args.scalar,
                   "an H x W .npy holds a speed W (default; M = Id / W^2) or a cost w per unit length (M = w^2 Id)")
        ->check(namedValue(core::parseScalarKind));
    cmd.add_option("--metric-spacing", args.meshSpacing,
                   "a metric on a mesh is sampled on a grid over the mesh's bounding box with this spacing "
                   "(default: half its finest size, 256 to 2048 nodes along the longer side)")
        ->check(CLI::NonNegativeNumber);
}

core::MetricField loadMetric(const MetricArgs& args) {
    if (core::isMeshMetricPath(args.spec)) {
        const core::MeshMetric m = core::readMeshMetric(args.spec);
        return m.toGrid(m.canvasFor(args.meshSpacing));
    }
    if (args.spec.size() > 4 && args.spec.compare(args.spec.size() - 4, 4, ".npy") == 0) {
        const core::ScalarKind kind = core::parseScalarKind(args.scalar);
        if (!(args.spacing > 0) || !std::isfinite(args.spacing)) throw UsageError("--spacing must be positive");
        return core::readMetricNpy(args.spec, parsePoint(args.origin, "--origin"), args.spacing, kind);
    }
    core::MetricField m = preset(args.spec, args);
    m.validate("--metric " + args.spec);
    return m;
}

}  // namespace riemesh::cli
