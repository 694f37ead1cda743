/// \file imaging_commands.cpp
/// The entry point of the imaging half of the command line (riemesh_cli_imaging.so; see
/// imaging_plugin.hpp): the image commands and the pictures of the other commands.

#include "imaging_plugin.hpp"

#include "riemesh/imaging/field_picture.hpp"
#include "riemesh/imaging/image_io.hpp"
#include "riemesh/imaging/quality_picture.hpp"

#include <opencv2/core.hpp>

namespace riemesh::cli {
namespace {

PictureWriter writerOf(cv::Mat picture) {
    return [picture](const std::string& path) { imaging::writeImage(path, picture); };
}

void registerCommands(CLI::App& app, const Context& ctx) {
    registerMetric(app, ctx);
    registerImage(app, ctx);
    registerTerrain(app, ctx);
}

PictureWriter renderFieldPicture(const core::Grid2<double>& field, const core::Grid2<std::int32_t>* labels,
                                 const imaging::FieldOverlay& overlay, const imaging::FieldPictureOptions& options) {
    return writerOf(imaging::renderField(field, labels, overlay, options));
}

PictureWriter renderQualityPicture(const core::QualityReport& report, const imaging::QualityPictureOptions& options) {
    return writerOf(imaging::renderQualityHistograms(report, options));
}

const ImagingPlugin kPlugin{kImagingPluginAbi, &registerCommands, &renderFieldPicture, &renderQualityPicture};

}  // namespace
}  // namespace riemesh::cli

extern "C" __attribute__((visibility("default"))) const riemesh::cli::ImagingPlugin* riemesh_cli_imaging() {
    return &riemesh::cli::kPlugin;
}
