// SPDX-License-Identifier: MIT
#pragma once
// The one CSV writer of every Baleka output (a solution's grid, the stitched run, the controller
// commands, a MuJoCo replay's sim.csv) and the names of the model's state and torque columns.
// Light on purpose: the simulation's translation units include it without any problem template.
//
//   baleka::write_csv("out.csv", {"t", "x"}, rows, 12, [&](baleka::CsvRow& row, long k) {
//     row << t[k] << x[k];
//   });

#include <collo/atomic_file.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace baleka {

/// One row of a CSV file: every value after the first is preceded by a comma.
class CsvRow {
 public:
  explicit CsvRow(std::ostream& out) : out_(out) {}
  template <class T>
  CsvRow& operator<<(const T& value) {
    if (!first_) out_ << ',';
    out_ << value;
    first_ = false;
    return *this;
  }

 private:
  std::ostream& out_;
  bool first_ = true;
};

/// Writes a header row of `columns`, then `rows` rows, row k written by `row(CsvRow&, k)`, with
/// numbers at `precision` significant digits. Atomic (collo::write_atomically): a temporary name,
/// then renamed; on failure nothing is left and collo::Error is thrown.
template <class Row>
void write_csv(const std::string& path, const std::vector<std::string>& columns, long rows,
               int precision, Row row) {
  collo::write_atomically(path, [&](std::ostream& out) {
    out.precision(precision);
    CsvRow header(out);
    for (const std::string& c : columns) header << c;
    out << '\n';
    for (long k = 0; k < rows; ++k) {
      CsvRow r(out);
      row(r, k);
      out << '\n';
    }
  });
}

/// The 24 states' column names: q (x_b, y_b, the legs' angles and deflections), then their rates
/// with a "d" in front.
inline std::vector<std::string> state_names() {
  static const char* q[12] = {"x_b", "y_b",    "th_ULA", "th_LLA", "th_URA", "th_LRA",
                              "D_A", "th_ULB", "th_LLB", "th_URB", "th_LRB", "D_B"};
  std::vector<std::string> names;
  for (const char* c : q) names.emplace_back(c);
  for (const char* c : q) names.push_back(std::string("d") + c);
  return names;
}
inline std::vector<std::string> torque_names() { return {"T_ULA", "T_URA", "T_ULB", "T_URB"}; }

}  // namespace baleka
