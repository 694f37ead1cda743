#pragma once
/// \file suggest.hpp
/// "Did you mean ...?" for unknown commands and options.

#include <string>
#include <vector>

namespace riemesh::cli {

/// Levenshtein distance between two strings.
std::size_t editDistance(const std::string& a, const std::string& b);

/// The candidate closest to `word` if it is close enough to be a plausible typo
/// (distance <= max(2, |word| / 3)), else an empty string.
std::string closest(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace riemesh::cli
