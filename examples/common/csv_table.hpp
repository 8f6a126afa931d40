// SPDX-License-Identifier: MIT
#pragma once
// A table as CSV: fields quoted only where they must be, numbers in their shortest exact form,
// the file written atomically (a reader sees the old table or the new one, never a part).
//
//   examples::write_csv_table("out/table.csv", {"index", "value"},
//                             {{"0", examples::csv_number(0.5)}});

#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include <collo/atomic_file.hpp>

namespace examples {

/// One CSV field: quoted when it holds a comma, a quote or a line break.
inline std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// A number as JSON writes it (shortest exact form); empty for NaN and infinities.
inline std::string csv_number(double v) { return std::isfinite(v) ? nlohmann::json(v).dump() : ""; }

/// `columns`, then each row's fields (already csv_text'd or csv_number'd), atomically.
inline void write_csv_table(const std::string& path, const std::vector<std::string>& columns,
                            const std::vector<std::vector<std::string>>& rows) {
  collo::write_atomically(path, [&](std::ostream& out) {
    const auto line = [&](const std::vector<std::string>& fields) {
      for (std::size_t i = 0; i < fields.size(); ++i) out << (i ? "," : "") << fields[i];
      out << '\n';
    };
    line(columns);
    for (const std::vector<std::string>& r : rows) line(r);
  });
}

}  // namespace examples
