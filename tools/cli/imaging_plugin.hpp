#pragma once
/// \file imaging_plugin.hpp
/// The command line in two halves, so that a command that never touches an image never loads
/// OpenCV (whose Debian build pulls in OpenGL, X11, LAPACK and TBB: most of a small run's time).
///
/// The `riemesh` executable holds the commands on meshes, domains and grid metrics. The
/// imaging half, the module riemesh_cli_imaging.so, holds the commands on images (`image`,
/// `metric`, `terrain`) and draws the pictures the other commands write with --png. The
/// executable loads it with dlopen when one of those commands runs, when a picture is asked
/// for, or when the full command list is printed. Both halves are built from the same tree;
/// the module's kImagingPluginAbi string is compared before use, so a module from another build
/// is refused with a clear error.

#include "command.hpp"

#include "riemesh/core/grid.hpp"
#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/imaging/picture_options.hpp"

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

namespace riemesh::cli {

/// A rendered picture; called with a path it encodes the picture in that file's format and
/// writes it atomically (core::InputError when that fails).
using PictureWriter = std::function<void(const std::string& path)>;

/// What the imaging module provides, as plain function pointers.
struct ImagingPlugin {
    const char* abi = nullptr;  ///< kImagingPluginAbi of the module's build
    /// Registers `image`, `metric` and `terrain` on the top-level app.
    void (*registerCommands)(CLI::App& app, const Context& ctx) = nullptr;
    /// Renders a field picture (imaging::renderField).
    PictureWriter (*fieldPicture)(const core::Grid2<double>& field, const core::Grid2<std::int32_t>* labels,
                                  const imaging::FieldOverlay& overlay,
                                  const imaging::FieldPictureOptions& options) = nullptr;
    /// Renders the quality histograms (imaging::renderQualityHistograms).
    PictureWriter (*qualityPicture)(const core::QualityReport& report,
                                    const imaging::QualityPictureOptions& options) = nullptr;
};

/// Names the layout of ImagingPlugin and the version both halves were built from.
inline constexpr const char* kImagingPluginAbi = "riemesh_cli_imaging 1 " RIEMESH_VERSION;
/// File name of the module; looked for beside the executable, then in the installed library
/// directory; the environment variable RIEMESH_CLI_IMAGING names another file.
inline constexpr const char* kImagingPluginFile = "riemesh_cli_imaging.so";
inline constexpr const char* kImagingPluginEnv = "RIEMESH_CLI_IMAGING";
/// The module's entry point: `extern "C" const ImagingPlugin* riemesh_cli_imaging()`.
inline constexpr const char* kImagingPluginEntry = "riemesh_cli_imaging";

/// The imaging module cannot be loaded (missing, or from another build); exit status 1.
class ModuleError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Loads the module on first use (thread-safe) and returns its functions. Throws ModuleError
/// naming the paths tried when it cannot be loaded.
const ImagingPlugin& imagingPlugin();

/// Shorthands for the module's picture functions.
PictureWriter fieldPicture(const core::Grid2<double>& field, const core::Grid2<std::int32_t>* labels,
                           const imaging::FieldOverlay& overlay = {}, const imaging::FieldPictureOptions& options = {});
PictureWriter qualityPicture(const core::QualityReport& report, const imaging::QualityPictureOptions& options = {});

}  // namespace riemesh::cli
