#pragma once
/// \file outputs.hpp
/// Output files of a command, all or nothing: checks of the names the user gave, and a set of
/// writes that removes what it already wrote when a later write fails.

#include <functional>
#include <string>
#include <vector>

namespace riemesh::cli {

/// Throws UsageError "<command>: <option> must name a <ext> file, got '<path>'" unless `path`
/// is empty or ends in `ext` (e.g. ".npy").
void requireExtension(const std::string& command, const std::string& path, const char* ext, const char* option);

/// The files a write to `path` makes: the Triangle set NAME.node and NAME.ele for a `.node` or
/// `.ele` path (NAME.edge is optional), else `path` itself.
std::vector<std::string> filesWrittenTo(const std::string& path);

/// A set of output files written one after the other (each write itself atomic). If the set is
/// not committed (a write threw, or anything after it did), the destructor removes every file
/// the set wrote, so a failed run leaves no partial output set behind.
class OutputSet {
public:
    OutputSet() = default;
    OutputSet(const OutputSet&) = delete;
    OutputSet& operator=(const OutputSet&) = delete;
    ~OutputSet();
    /// Runs `write`, which must write `path`; an empty path skips it. A `.node` or `.ele` path
    /// stands for the Triangle set NAME.node / NAME.ele / NAME.edge, all removed on failure.
    void write(const std::string& path, const std::function<void()>& write);
    /// Keeps the files.
    void commit() { committed_ = true; }

private:
    std::vector<std::string> written_;
    bool committed_ = false;
};

}  // namespace riemesh::cli
