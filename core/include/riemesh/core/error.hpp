#pragma once
/// \file error.hpp
/// Exception types used by every riemesh module.
///
/// Library code never aborts or exits: bad input and broken preconditions throw.
/// `InputError` is for things a user handed us (files, parameters); its message
/// names the input, the place and what is wrong, e.g.
/// "shape.poly:12: segment 7 uses vertex 40; the file has 38 vertices".

#include <stdexcept>
#include <string>

namespace riemesh::core {

/// Bad user input (file contents, parameters, metrics). The CLI maps it to exit status 1.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Build "source:line: what" (line <= 0 omits the line number).
inline std::string located(const std::string& source, long line, const std::string& what) {
    std::string s = source;
    if (line > 0) s += ":" + std::to_string(line);
    return s + ": " + what;
}

/// Throw an InputError with a located message.
[[noreturn]] inline void failAt(const std::string& source, long line, const std::string& what) {
    throw InputError(located(source, line, what));
}

}  // namespace riemesh::core
