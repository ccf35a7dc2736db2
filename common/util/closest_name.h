#pragma once
// "Did you mean ...?" for a name the user mistyped: the known name nearest to
// it by edit distance, when it is near enough to be a plausible typo.

#include <string>
#include <vector>

namespace gp {

// Optimal string alignment distance: insertions, deletions, substitutions
// and swaps of two neighbouring characters each cost 1.
int edit_distance(const std::string& a, const std::string& b);

// The name in `names` closest to `word`, or "" when none is close: at most
// max(1, length / 3) edits away (length of the longer name), or, for a word of
// 4 or more characters, one containing the other ("envs" for
// "envs_per_actor"). Ties go to the earlier name.
std::string closest_name(const std::string& word, const std::vector<std::string>& names);

}  // namespace gp
