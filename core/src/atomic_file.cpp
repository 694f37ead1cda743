#include "riemesh/core/atomic_file.hpp"

#include "riemesh/core/error.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>
#include <system_error>

#include <unistd.h>

namespace riemesh::core {

namespace fs = std::filesystem;

namespace {

std::string tempNameFor(const std::string& path) {
    static std::atomic<unsigned> counter{0};
    const fs::path p(path);
    std::random_device rd;
    std::string name(".");
    name += p.filename().string();
    name +=
        ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" + std::to_string(rd() % 100000);
    return (p.parent_path() / name).string();
}

}  // namespace

AtomicFile::AtomicFile(std::string path, bool binary) : path_(std::move(path)) {
    if (path_.empty()) throw InputError("output file name is empty");
    if (fs::is_directory(path_)) throw InputError(path_ + ": cannot write: it is a directory");
    temp_ = tempNameFor(path_);
    out_.open(temp_, binary ? std::ios::out | std::ios::binary | std::ios::trunc : std::ios::out | std::ios::trunc);
    if (!out_) {
        const int err = errno;
        throw InputError(path_ + ": cannot create file: " + std::strerror(err));
    }
}

AtomicFile::~AtomicFile() {
    if (!done_) {
        out_.close();
        std::error_code ec;
        fs::remove(temp_, ec);
    }
}

void AtomicFile::commit() {
    if (done_) return;
    out_.flush();
    const bool good = bool(out_);
    out_.close();
    done_ = true;
    std::error_code ec;
    if (!good || out_.fail()) {
        fs::remove(temp_, ec);
        throw InputError(path_ + ": write failed (disk full or I/O error)");
    }
    fs::rename(temp_, path_, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(temp_, ignored);
        throw InputError(path_ + ": cannot replace file: " + ec.message());
    }
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& fill, bool binary) {
    AtomicFile file(path, binary);
    fill(file.stream());
    file.commit();
}

}  // namespace riemesh::core
