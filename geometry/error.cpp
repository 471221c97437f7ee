// Typo suggestions for bad user input (geometry/error.hpp).
#include "geometry/error.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

namespace facetray {

namespace {

// Case-insensitive Levenshtein distance (insert, delete, substitute each cost 1), two-row dynamic programme.
size_t edit_distance(const std::string& a, const std::string& b) {
  auto lower = [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); };
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t subst = prev[j - 1] + (lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  // A typo rarely changes more than a third of a word; short words get a floor of 2 edits.
  const size_t limit = std::max<size_t>(2, word.size() / 3);
  size_t best = std::numeric_limits<size_t>::max();
  std::string match;
  for (const auto& c : candidates) {
    const size_t d = edit_distance(word, c);
    if (d < best) {  // strict: ties keep the earlier candidate, so results do not depend on later entries
      best = d;
      match = c;
    }
  }
  return best <= limit ? match : std::string();
}

}  // namespace facetray
