// SPDX-License-Identifier: MIT
#pragma once
// The name of a contact point's block, "contact <S> <kind>", made at compile time so that a
// block type can hand it out as its `name` (variables.hpp's VariableBlock).

#include <cstddef>

namespace collo::contact::detail {

template <std::size_t N>
struct PointLabel {
  char text[N + 24]{};  // "contact ", up to 10 digits, a space, the kind and its '\0'
};

template <int S, std::size_t N>
constexpr PointLabel<N> point_label(const char (&kind)[N]) {
  static_assert(S >= 0, "collo: contact points are numbered from 0");
  PointLabel<N> label{};
  int k = 0;
  for (const char c : "contact ")
    if (c != '\0') label.text[k++] = c;
  char digits[10]{};
  int count = 0;
  for (int s = S; count == 0 || s > 0; s /= 10) digits[count++] = static_cast<char>('0' + s % 10);
  while (count > 0) label.text[k++] = digits[--count];
  label.text[k++] = ' ';
  for (std::size_t i = 0; i + 1 < N; ++i) label.text[k++] = kind[i];
  return label;
}

}  // namespace collo::contact::detail
