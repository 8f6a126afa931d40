// SPDX-License-Identifier: MIT
#pragma once
// The best-solution rule of `baleka pipeline --select` (5.3), parsed on its own: no model, no
// problem template, so the fuzzer (fuzz/selection.fuzz.cpp) and the tests call it on a string.
// Ranking the solutions by it is baleka_metrics.hpp's select().

#include <collo/error.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "../../common/parse_text.hpp"

namespace baleka {

/// A category of 5.3 is one of the letters A-H (category_value() in baleka_metrics.hpp).
inline void check_category(char category) {
  COLLO_CHECK(category >= 'A' && category <= 'H',
              "unknown category '" << examples::printable(std::string_view(&category, 1))
                                   << "' (expected A-H)");
}

/// A selection rule: one category, or a weighted sum of the per-category ranks.
struct Selection {
  std::vector<std::pair<char, double>> weights;  ///< category, weight

  /// "B" (one category) or "weighted:A=1,B=1,D=1,G=1": each category at most once, weights
  /// finite decimal numbers >= 0, no empty item (so no trailing ',').
  static Selection parse(const std::string& text) {
    Selection s;
    if (text.size() == 1) {
      check_category(text[0]);
      s.weights.emplace_back(text[0], 1.0);
      return s;
    }
    const std::string prefix = "weighted:";
    COLLO_CHECK(text.rfind(prefix, 0) == 0,
                "selection '" << examples::printable(text)
                              << "' (expected a category A-H or weighted:A=1,B=2,...)");
    const std::string_view items = std::string_view(text).substr(prefix.size());
    COLLO_CHECK(!items.empty(),
                "selection '" << examples::printable(text) << "' names no category");
    std::size_t begin = 0;
    while (true) {
      const std::size_t comma = items.find(',', begin);
      const std::string_view item =
          items.substr(begin, comma == std::string_view::npos ? items.npos : comma - begin);
      COLLO_CHECK(item.size() >= 3 && item[1] == '=', "selection item '"
                                                          << examples::printable(item)
                                                          << "' (expected <category>=<weight>)");
      check_category(item[0]);
      for (const auto& [category, weight] : s.weights) {
        (void)weight;
        COLLO_CHECK(category != item[0], "selection '" << examples::printable(text)
                                                       << "' names category " << category
                                                       << " twice");
      }
      const std::optional<double> w = examples::parse_double(item.substr(2));
      COLLO_CHECK(w && *w >= 0, "selection weight '" << examples::printable(item.substr(2))
                                                     << "' (expected a number >= 0)");
      s.weights.emplace_back(item[0], *w);
      if (comma == std::string_view::npos) break;
      begin = comma + 1;
    }
    return s;
  }
  /// The default: the categories the dissertation weighs for its 1.5 and 4.0 m/s choices (5.3.1:
  /// "best in Category A, B, D, and G"), equally.
  static Selection standard() { return parse("weighted:A=1,B=1,D=1,G=1"); }
  std::string describe() const {
    std::ostringstream out;
    for (std::size_t i = 0; i < weights.size(); ++i)
      out << (i ? " + " : "") << weights[i].second << " x rank(" << weights[i].first << ")";
    return out.str();
  }
};

}  // namespace baleka
