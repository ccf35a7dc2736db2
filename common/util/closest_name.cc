#include "util/closest_name.h"

#include <algorithm>
#include <climits>

namespace gp {

int edit_distance(const std::string& a, const std::string& b) {
  const size_t n = a.size(), m = b.size();
  // d[i][j]: distance between the first i characters of a and the first j of b.
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (size_t i = 1; i <= n; ++i) {
    for (size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

std::string closest_name(const std::string& word, const std::vector<std::string>& names) {
  // Names longer than this are not field or method names; skip the quadratic work.
  constexpr size_t kLongest = 256;
  if (word.empty() || word.size() > kLongest) return {};
  std::string best;
  int best_distance = INT_MAX;
  for (const std::string& name : names) {
    if (name.empty() || name == word || name.size() > kLongest) continue;
    const int distance = edit_distance(word, name);
    const size_t longer = std::max(word.size(), name.size());
    const bool near = distance <= std::max<int>(1, static_cast<int>(longer / 3));
    const std::string& shorter = word.size() < name.size() ? word : name;
    const std::string& other = word.size() < name.size() ? name : word;
    const bool contained = shorter.size() >= 4 && other.find(shorter) != std::string::npos;
    if ((near || contained) && distance < best_distance) {
      best = name;
      best_distance = distance;
    }
  }
  return best;
}

}  // namespace gp
