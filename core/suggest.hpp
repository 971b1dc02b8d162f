// Nearest-name suggestions for misspelt keys, columns and choices ("did you mean ...?").
//
// Uses the optimal-string-alignment distance (Levenshtein with adjacent transpositions), so
// "sbset_radius" -> "subset_radius" (one deletion) and "raduis" -> "radius" (one swap) both
// count as one edit.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rocklab::core {

// Optimal-string-alignment edit distance, case-insensitive.
std::size_t EditDistance(std::string_view a, std::string_view b);

// The candidate nearest to `name` when it is close enough to be a likely typo: at most
// max(2, |name| / 3) edits away. Ties go to the earlier candidate.
std::optional<std::string> ClosestName(std::string_view name,
                                       const std::vector<std::string>& candidates);

// "'a', 'b' and 'c'" for messages.
std::string QuotedList(const std::vector<std::string>& names);

}  // namespace rocklab::core
