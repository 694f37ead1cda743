#include "outputs.hpp"

#include "command.hpp"

#include <filesystem>

namespace riemesh::cli {

void requireExtension(const std::string& command, const std::string& path, const char* ext, const char* option) {
    if (!path.empty() && std::filesystem::path(path).extension() != ext)
        throw UsageError(command + ": " + option + " must name a " + ext + " file, got '" + path + "'");
}

OutputSet::~OutputSet() {
    if (committed_) return;
    std::error_code ec;
    for (const std::string& p : written_) std::filesystem::remove(p, ec);
}

void OutputSet::write(const std::string& path, const std::function<void()>& write) {
    if (path.empty()) return;
    write();
    written_.push_back(path);
}

}  // namespace riemesh::cli
