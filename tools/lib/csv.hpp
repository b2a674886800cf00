// CSV files with a header row of column names and numeric rows (the formats of the rig's data:
// the disturbance-run trace, the static test, the hammer test).
#pragma once
#include <string>
#include <vector>

namespace jtf::tools {

struct CsvTable {
  std::string path;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[j][i]: row i of column j

  std::size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
  // The named column; throws InputError "<path>: missing column '<name>'".
  const std::vector<double>& column(const std::string& name) const;
};

// Reads a CSV file. Throws InputError naming the file and the line for: a missing file, an
// empty file, a row with the wrong number of fields, a field that is not a number, NaN or Inf.
CsvTable read_csv(const std::string& path);

// Writes columns (all the same length) with a header.
void write_csv(const std::string& path, const std::vector<std::string>& names,
               const std::vector<std::vector<double>>& columns);

}  // namespace jtf::tools
