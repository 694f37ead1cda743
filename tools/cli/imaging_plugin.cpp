#include "imaging_plugin.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace riemesh::cli {
namespace {

/// Where the module may be: $RIEMESH_CLI_IMAGING alone when set; else beside the executable
/// (the build tree), then in the installed library directory relative to it.
std::vector<std::filesystem::path> candidatePaths() {
    if (const char* env = std::getenv(kImagingPluginEnv); env && *env) return {env};
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) return {kImagingPluginFile};  // let dlopen search the library path
    const std::filesystem::path bin = exe.parent_path();
    return {bin / kImagingPluginFile, (bin / RIEMESH_CLI_LIB_FROM_BIN / kImagingPluginFile).lexically_normal()};
}

const ImagingPlugin& loadPlugin() {
    using Entry = const ImagingPlugin* (*)();
    std::string tried;
    const std::vector<std::filesystem::path> paths = candidatePaths();
    for (const std::filesystem::path& path : paths) {
        std::error_code ec;
        if (paths.size() > 1 && !std::filesystem::exists(path, ec)) {
            tried += (tried.empty() ? "" : ", ") + path.string() + " (missing)";
            continue;
        }
        void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            tried += (tried.empty() ? "" : ", ") + path.string() + " (" + ::dlerror() + ")";
            continue;
        }
        const auto entry = reinterpret_cast<Entry>(::dlsym(handle, kImagingPluginEntry));
        const ImagingPlugin* plugin = entry ? entry() : nullptr;
        if (!plugin || !plugin->abi || std::string(plugin->abi) != kImagingPluginAbi) {
            const std::string built = plugin && plugin->abi ? plugin->abi : "not a riemesh imaging module";
            ::dlclose(handle);
            tried += (tried.empty() ? "" : ", ") + path.string() + " (" + built + ", this program needs '" +
                     kImagingPluginAbi + "')";
            continue;
        }
        return *plugin;  // the handle stays open for the life of the process
    }
    throw ModuleError(std::string("cannot load the imaging commands module: tried ") + tried +
                      "; reinstall riemesh or set " + kImagingPluginEnv + " to the path of " + kImagingPluginFile);
}

}  // namespace

const ImagingPlugin& imagingPlugin() {
    static const ImagingPlugin& plugin = loadPlugin();
    return plugin;
}

PictureWriter fieldPicture(const core::Grid2<double>& field, const core::Grid2<std::int32_t>* labels,
                           const imaging::FieldOverlay& overlay, const imaging::FieldPictureOptions& options) {
    return imagingPlugin().fieldPicture(field, labels, overlay, options);
}

PictureWriter qualityPicture(const core::QualityReport& report, const imaging::QualityPictureOptions& options) {
    return imagingPlugin().qualityPicture(report, options);
}

}  // namespace riemesh::cli
