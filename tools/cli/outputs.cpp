#include "outputs.hpp"

#include "command.hpp"

#include <filesystem>

namespace riemesh::cli {

void requireExtension(const std::string& command, const std::string& path, const char* ext, const char* option) {
    if (!path.empty() && std::filesystem::path(path).extension() != ext)
        throw UsageError(command + ": " + option + " must name a " + ext + " file, got '" + path + "'");
}

std::vector<std::string> filesWrittenTo(const std::string& path) {
    const std::filesystem::path p(path);
    if (p.extension() != ".node" && p.extension() != ".ele") return {path};
    std::vector<std::string> out;
    for (const char* ext : {".node", ".ele"}) out.push_back(std::filesystem::path(p).replace_extension(ext).string());
    return out;
}

OutputSet::~OutputSet() {
    if (committed_) return;
    std::error_code ec;
    for (const std::string& p : written_) std::filesystem::remove(p, ec);
}

void OutputSet::write(const std::string& path, const std::function<void()>& write) {
    if (path.empty()) return;
    write();
    const std::filesystem::path p(path);
    if (p.extension() != ".node" && p.extension() != ".ele") {
        written_.push_back(path);
        return;
    }
    // A Triangle mesh is the set NAME.node, NAME.ele and (when written) NAME.edge.
    for (const char* ext : {".node", ".ele", ".edge"}) {
        const std::filesystem::path part = std::filesystem::path(p).replace_extension(ext);
        if (std::filesystem::exists(part)) written_.push_back(part.string());
    }
}

}  // namespace riemesh::cli
