#pragma once
// Private: the free-form token stream of the MEDIT formats (.mesh, .sol): keywords and numbers
// separated by any white space, '#' comments to the end of the line, each token with its line.

#include "riemesh/core/error.hpp"

#include <istream>
#include <string>

namespace riemesh::core::detail {

class MeditTokens {
public:
    MeditTokens(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}

    /// The next token, or "" at the end of the file.
    std::string next();
    /// The next token; fails with "unexpected end of file; expected <expected>" at the end.
    std::string need(const std::string& expected);
    /// The next token as a finite double / an integer in [lo, hi].
    double real(const std::string& what);
    long integer(const std::string& what, long lo, long hi);
    /// Line of the last token read.
    long line() const { return line_; }
    const std::string& source() const { return source_; }
    [[noreturn]] void fail(const std::string& what) const { failAt(source_, line_, what); }

private:
    std::istream& in_;
    std::string source_;
    long line_ = 1;     // line of the last token
    long current_ = 1;  // line the stream is on
};

/// Reads "MeshVersionFormatted <1|2>" and "Dimension <2|3>"; returns the dimension.
int readMeditHeader(MeditTokens& t);
/// Lower-case copy (MEDIT keywords are case-insensitive).
std::string lowerCase(std::string s);

}  // namespace riemesh::core::detail
