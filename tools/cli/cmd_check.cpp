/// \file cmd_check.cpp
/// `riemesh check FILE.poly [--svg drawing.svg]`: validate a domain, print its summary, draw it.

#include "command.hpp"

#include "riemesh/core/domain.hpp"
#include "riemesh/core/svg.hpp"

#include <cstdio>
#include <memory>
#include <string>

namespace riemesh::cli {

namespace {

struct CheckArgs {
    std::string input;
    std::string svg;
    double widthPx = 800;
};

void printSummary(const std::string& path, const core::Domain& d) {
    const core::Box2 b = d.bounds();
    const auto [seg, len] = d.shortestSegment();
    const auto [vertex, angle] = d.smallestAngleDeg();
    const int first = d.data().firstIndex;
    const std::size_t holes = d.holeCount();
    std::printf("%s: valid domain\n", path.c_str());
    std::printf("  vertices:             %zu\n", d.vertices().size());
    std::printf("  segments:             %zu\n", d.segments().size());
    std::printf("  boundary loops:       %zu (%zu outer, %zu holes)\n", d.loops().size(), d.loops().size() - holes, holes);
    std::printf("  hole points:          %zu\n", d.data().holes.size());
    std::printf("  regions:              %zu\n", d.data().regions.size());
    std::printf("  area:                 %.10g\n", d.area());
    std::printf("  bounding box:         [%.10g, %.10g] x [%.10g, %.10g]\n", b.min.x(), b.max.x(), b.min.y(), b.max.y());
    std::printf("  shortest segment:     %.10g (segment %d)\n", len, seg + first);
    std::printf("  smallest input angle: %.6g deg (at vertex %d)\n", angle, vertex + first);
}

}  // namespace

void registerCheck(CLI::App& app, const Context& ctx) {
    auto args = std::make_shared<CheckArgs>();
    CLI::App* cmd = app.add_subcommand("check", "Validate a Triangle .poly domain, print a summary and optionally draw it");
    cmd->add_option("file", args->input, "domain file (.poly; vertices may be in NAME.node)")->required();
    cmd->add_option("--svg", args->svg, "write a drawing of the domain (holes shaded, hole points as crosses)");
    cmd->add_option("--svg-width", args->widthPx, "drawing width in pixels")->check(CLI::Range(16.0, 100000.0));
    cmd->callback([args, &ctx]() {
        core::Domain d;
        {
            Stage s(ctx, "read and validate " + args->input);
            d = core::readPoly(args->input);
        }
        printSummary(args->input, d);
        if (!args->svg.empty()) {
            Stage s(ctx, "draw " + args->svg);
            core::SvgOptions o;
            o.widthPx = args->widthPx;
            core::writeDomainSvg(args->svg, d, o);
            std::printf("  drawing:              %s\n", args->svg.c_str());
        }
    });
}

}  // namespace riemesh::cli
