/// \file cmd_convert.cpp
/// `riemesh convert IN OUT`: convert a triangle mesh between formats, chosen by extension.

#include "command.hpp"

#include "outputs.hpp"

#include "riemesh/core/mesh_io.hpp"
#include "riemesh/core/metric_io.hpp"

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

namespace riemesh::cli {

namespace {

struct ConvertArgs {
    std::string input, output;
    std::string metric, metricOut;  ///< a metric on the input mesh and where to write it
    bool yDown = false;
    double strokeWidthPx = 0.75;
    std::string stroke = "#1f2937";
};

}  // namespace

void registerConvert(CLI::App& app, const Context& ctx) {
    auto args = std::make_shared<ConvertArgs>();
    CLI::App* cmd = app.add_subcommand(
        "convert",
        "Convert a triangle mesh (read .node/.ele, .msh or .mesh; write .node/.ele, .msh, .mesh, .vtk, .obj or .svg), "
        "and a metric on it between .sol, .msh and .node");
    cmd->add_option(
           "input", args->input,
           "input mesh (NAME.node or NAME.ele means the Triangle pair; .msh is gmsh 4.1 ASCII; .mesh is MEDIT)")
        ->required();
    cmd->add_option("output", args->output, "output mesh; the format follows the extension")->required();
    auto* metric = cmd->add_option("--metric", args->metric,
                                   "a metric on the input mesh: FILE.sol (values only), or FILE.msh / FILE.node "
                                   "with 3 values m11 m12 m22 (or 1 size) per vertex and as many vertices");
    cmd->add_option("--metric-out", args->metricOut,
                    "write the metric: FILE.sol (MEDIT, tensors m11 m12 m22), FILE.msh ($NodeData, 3 components) "
                    "or FILE.node (3 attributes), on the output mesh's vertices")
        ->needs(metric);
    cmd->add_flag("--svg-y-down", args->yDown, "SVG: draw +y downwards (image rows) instead of upwards");
    cmd->add_option("--svg-stroke", args->stroke, "SVG: edge colour (CSS)");
    cmd->add_option("--svg-stroke-width", args->strokeWidthPx, "SVG: edge width in pixels")
        ->check(CLI::Range(0.0, 100.0));
    cmd->callback([args, &ctx]() {
        core::meshFormatOf(args->output);  // fail on a bad output name before reading
        if (!args->metricOut.empty() && !core::isMeshMetricPath(args->metricOut))
            throw UsageError("convert: --metric-out must name a .sol, .msh or .node file, got '" + args->metricOut +
                             "'");
        core::TriMesh m;
        std::optional<core::MeshMetric> metric;
        {
            Stage s(ctx, "read " + args->input);
            m = core::readMesh(args->input);
            if (!args->metric.empty()) {
                const core::MeshMetric given = core::readMeshMetric(args->metric, args->input);
                metric.emplace(m, given.tensors(), args->metric);
            }
        }
        core::MeshWriteOptions o;
        o.svg.yUp = !args->yDown;
        o.svg.stroke = args->stroke;
        o.svg.strokeWidthPx = args->strokeWidthPx;
        {
            Stage s(ctx, "write " + args->output);
            OutputSet out;
            out.write(args->output, [&] { core::writeMesh(args->output, m, o); });
            out.write(args->metricOut, [&] { core::writeMeshMetric(args->metricOut, *metric); });
            out.commit();
        }
        std::printf("%s -> %s: %zu vertices, %zu triangles, %d attributes per vertex, %zu constrained edges\n",
                    args->input.c_str(), args->output.c_str(), m.vertexCount(), m.triangleCount(), m.attributeCount,
                    m.edges.size());
        if (!args->metricOut.empty())
            std::printf("metric %s -> %s: %zu tensors\n", args->metric.c_str(), args->metricOut.c_str(),
                        metric->tensors().size());
    });
}

}  // namespace riemesh::cli
