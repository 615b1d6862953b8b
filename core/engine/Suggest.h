// "did you mean": the closest of a list of names to a misspelt one.
#pragma once

#include <string>
#include <vector>

namespace rf {

/// Levenshtein distance.
size_t editDistance(const std::string& a, const std::string& b);

/// The candidate nearest to `word` within max(floor, |word| / 3) edits and fewer than |word|,
/// or "" when none is.
std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates,
                         size_t floor = 2);

/// ` (did you mean "NAME"?)` for the closest candidate, or "".
std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates,
                       size_t floor = 2);

} // namespace rf
