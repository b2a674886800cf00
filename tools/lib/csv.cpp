#include "tools/lib/csv.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "tools/lib/input_error.hpp"

namespace jtf::tools {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) {
    const auto first = field.find_first_not_of(" \t\r");
    const auto last = field.find_last_not_of(" \t\r");
    fields.push_back(first == std::string::npos ? "" : field.substr(first, last - first + 1));
  }
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

}  // namespace

const std::vector<double>& CsvTable::column(const std::string& name) const {
  for (std::size_t j = 0; j < names.size(); ++j)
    if (names[j] == name) return columns[j];
  throw InputError(path + ": missing column '" + name + "'");
}

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  CsvTable table;
  table.path = path;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": empty file");
  table.names = split(line);
  table.columns.resize(table.names.size());
  for (std::size_t line_no = 2; std::getline(in, line); ++line_no) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> fields = split(line);
    const std::string where = path + ":" + std::to_string(line_no);
    if (fields.size() != table.names.size())
      throw InputError(where + ": " + std::to_string(fields.size()) + " fields, header has " +
                       std::to_string(table.names.size()));
    for (std::size_t j = 0; j < fields.size(); ++j) {
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(fields[j], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != fields[j].size())
        throw InputError(where + ": column '" + table.names[j] + "': '" + fields[j] +
                         "' is not a number");
      if (!std::isfinite(v))
        throw InputError(where + ": column '" + table.names[j] + "': NaN or Inf");
      table.columns[j].push_back(v);
    }
  }
  return table;
}

void write_csv(const std::string& path, const std::vector<std::string>& names,
               const std::vector<std::vector<double>>& columns) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot write");
  out.precision(10);
  for (std::size_t j = 0; j < names.size(); ++j) out << (j ? "," : "") << names[j];
  out << '\n';
  const std::size_t rows = columns.empty() ? 0 : columns[0].size();
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t j = 0; j < columns.size(); ++j) out << (j ? "," : "") << columns[j][i];
    out << '\n';
  }
}

}  // namespace jtf::tools
