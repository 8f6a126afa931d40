// SPDX-License-Identifier: MIT
#pragma once
// The simulation's input files parsed from text: the pipeline's commands.csv and stitched.csv
// (baleka_sim.hpp's Commands and Plan). No MuJoCo here, so that the fuzzers
// (fuzz/commands_csv.fuzz.cpp, fuzz/plan_csv.fuzz.cpp) and the tests call them on a string;
// read_commands()/read_plan() open the file and call these. Every defect throws collo::Error
// naming the file (`path`, only for the message), the line and what was expected.

#include <Eigen/Core>
#include <algorithm>
#include <collo/error.hpp>
#include <istream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "../../common/parse_text.hpp"
#include "baleka_sim.hpp"

namespace baleka::sim {

namespace csv_detail {

inline const std::vector<std::string>& coordinate_names() {
  static const std::vector<std::string> q = {"x_b",    "y_b",    "th_ULA", "th_LLA",
                                             "th_URA", "th_LRA", "D_A",    "th_ULB",
                                             "th_LLB", "th_URB", "th_LRB", "D_B"};
  return q;
}

inline std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = line.find(',', begin);
    fields.push_back(line.substr(begin, comma == std::string::npos ? line.npos : comma - begin));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return fields;
}

/// A CSV table: the header, and per data line its fields and its line number.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> line;
};

inline Table read_table(std::istream& in, const std::string& path, const char* what) {
  Table table;
  std::string text;
  int number = 0;
  while (std::getline(in, text)) {
    COLLO_CHECK(number < std::numeric_limits<int>::max(),
                what << " '" << path << "' has too many lines");
    ++number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (number == 1) {
      COLLO_CHECK(!text.empty(),
                  what << " '" << path << "' line 1 is empty (expected a CSV header)");
      table.header = split(text);
      continue;
    }
    if (text.empty()) continue;
    std::vector<std::string> fields = split(text);
    COLLO_CHECK(fields.size() == table.header.size(),
                what << " '" << path << "' line " << number << " has " << fields.size()
                     << " fields (expected " << table.header.size()
                     << " as in its header; truncated?)");
    table.rows.push_back(std::move(fields));
    table.line.push_back(number);
  }
  COLLO_CHECK(number > 0, what << " '" << path << "' is empty (expected a CSV header)");
  COLLO_CHECK(table.rows.size() >= 2, what << " '" << path << "' has " << table.rows.size()
                                           << " data rows (expected >= 2)");
  return table;
}

inline int column(const Table& table, const std::string& name, const std::string& path,
                  const char* what) {
  const auto it = std::find(table.header.begin(), table.header.end(), name);
  COLLO_CHECK(it != table.header.end(),
              what << " '" << path << "' line 1 has no column '" << name << "'");
  COLLO_CHECK(std::find(it + 1, table.header.end(), name) == table.header.end(),
              what << " '" << path << "' line 1 has column '" << name << "' twice");
  return static_cast<int>(it - table.header.begin());
}

inline double number(const Table& table, int row, int col, const std::string& path,
                     const char* what) {
  const std::string& field = table.rows[row][col];
  const std::optional<double> v = examples::parse_double(field);
  COLLO_CHECK(v, what << " '" << path << "' line " << table.line[row] << " column '"
                      << examples::printable(table.header[col]) << "' is '"
                      << examples::printable(field) << "' (expected a finite number)");
  return *v;
}

inline Eigen::VectorXd read_time(const Table& table, int col, const std::string& path,
                                 const char* what) {
  Eigen::VectorXd t(table.rows.size());
  for (int r = 0; r < t.size(); ++r) {
    t[r] = number(table, r, col, path, what);
    COLLO_CHECK(r == 0 || t[r] > t[r - 1],
                what << " '" << path << "' line " << table.line[r] << ": time " << t[r]
                     << " does not increase (previous " << t[r - 1] << ")");
  }
  return t;
}

/// Throws unless the header is exactly `expected`, naming the first column that differs.
inline void check_columns(const Table& table, const std::vector<std::string>& expected,
                          const std::string& path, const char* what) {
  for (std::size_t i = 0; i < std::max(expected.size(), table.header.size()); ++i) {
    const std::string got = i < table.header.size() ? table.header[i] : "(none)";
    const std::string want = i < expected.size() ? expected[i] : "(none)";
    COLLO_CHECK(got == want, what << " '" << path << "' line 1 column " << i + 1 << " is '"
                                  << examples::printable(got) << "' (expected '" << want << "')");
  }
}

}  // namespace csv_detail

/// The plan's 24 state columns (baleka_csv.hpp's state_names()): q in collo's order, then "d"q.
inline std::vector<std::string> state_columns() {
  std::vector<std::string> names = csv_detail::coordinate_names();
  for (const std::string& c : csv_detail::coordinate_names()) names.push_back("d" + c);
  return names;
}

/// commands.csv from `in`: exactly the columns t, phase, pos_/vel_ of each motor, torque_ of
/// each; at least 2 rows; t increasing; every number finite; no empty phase.
inline Commands parse_commands(std::istream& in, const std::string& path) {
  using namespace csv_detail;
  const char* what = "commands file";
  const Table table = read_table(in, path, what);
  std::vector<std::string> expected = {"t", "phase"};
  for (const char* m : kMotorNames) {
    expected.push_back(std::string("pos_") + m);
    expected.push_back(std::string("vel_") + m);
  }
  for (const char* m : kMotorNames) expected.push_back(std::string("torque_") + m);
  check_columns(table, expected, path, what);
  Commands c;
  c.path = path;
  c.t = read_time(table, 0, path, what);
  const int n = static_cast<int>(table.rows.size());
  c.position.resize(n, 4);
  c.velocity.resize(n, 4);
  c.torque.resize(n, 4);
  for (int r = 0; r < n; ++r) {
    c.phase.push_back(table.rows[r][1]);
    COLLO_CHECK(!c.phase.back().empty(),
                what << " '" << path << "' line " << table.line[r] << " has an empty phase");
    for (int m = 0; m < 4; ++m) {
      c.position(r, m) = number(table, r, 2 + 2 * m, path, what);
      c.velocity(r, m) = number(table, r, 3 + 2 * m, path, what);
      c.torque(r, m) = number(table, r, 10 + m, path, what);
    }
  }
  return c;
}

/// stitched.csv from `in`: columns t, phase and the 24 states (state_columns()) each once, in
/// any order, others ignored; at least 2 rows; t increasing; the used numbers finite.
inline Plan parse_plan(std::istream& in, const std::string& path) {
  using namespace csv_detail;
  const char* what = "plan file";
  const Table table = read_table(in, path, what);
  Plan plan;
  plan.path = path;
  plan.t = read_time(table, column(table, "t", path, what), path, what);
  const int phase = column(table, "phase", path, what);
  const std::vector<std::string> names = state_columns();
  std::vector<int> cols;
  for (const std::string& n : names) cols.push_back(column(table, n, path, what));
  const int rows = static_cast<int>(table.rows.size());
  plan.x.resize(rows, 24);
  for (int r = 0; r < rows; ++r) {
    plan.phase.push_back(table.rows[r][phase]);
    for (int i = 0; i < 24; ++i) plan.x(r, i) = number(table, r, cols[i], path, what);
  }
  return plan;
}

}  // namespace baleka::sim
