// "Did you mean" suggestions for misspelt names (subcommands, options, config fields).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace adaptune {

// Levenshtein distance between a and b.
std::size_t EditDistance(const std::string& a, const std::string& b);

// The known name nearest to `word` when it is close enough to be a typo ("" otherwise).
std::string Nearest(const std::string& word, const std::vector<std::string>& known);

}  // namespace adaptune
