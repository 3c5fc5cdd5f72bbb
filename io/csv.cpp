#include "io/csv.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace talus::io {

std::vector<std::string> split_csv_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    const auto a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return cells;
}

namespace {
void append_number(std::string& out, double x) {
  if (std::isnan(x)) {
    out += "nan";
    return;
  }
  if (std::isinf(x)) {
    out += x > 0 ? "inf" : "-inf";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);  // shortest round-trip form
  out.append(buf, r.ptr);
}

void append_field(std::string& out, const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) {
    out += s;
    return;
  }
  out += '"';
  for (char ch : s) {
    if (ch == '"') out += '"';
    out += ch;
  }
  out += '"';
}
}  // namespace

CsvTable::CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {
  if (columns_.empty()) throw std::invalid_argument("CsvTable: at least one column is needed");
}

void CsvTable::add_row(std::span<const double> values) {
  if (values.size() != columns_.size())
    throw std::invalid_argument("CsvTable: row has " + std::to_string(values.size()) + " values for " +
                                std::to_string(columns_.size()) + " columns");
  data_.insert(data_.end(), values.begin(), values.end());
}

std::vector<double> CsvTable::column(std::size_t index) const {
  if (index >= columns_.size()) throw std::out_of_range("CsvTable: no column " + std::to_string(index));
  std::vector<double> out(rows());
  for (std::size_t r = 0; r < out.size(); ++r) out[r] = at(r, index);
  return out;
}

std::vector<double> CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return column(i);
  throw std::out_of_range("CsvTable: no column named '" + name + "'");
}

std::string CsvTable::text() const {
  std::string out;
  out.reserve(24 * (data_.size() + columns_.size()));
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i) out += ',';
    append_field(out, columns_[i]);
  }
  out += '\n';
  const std::size_t n = columns_.size();
  for (std::size_t r = 0; r < rows(); ++r) {
    for (std::size_t i = 0; i < n; ++i) {
      if (i) out += ',';
      append_number(out, data_[r * n + i]);
    }
    out += '\n';
  }
  return out;
}

void CsvTable::write(const std::filesystem::path& path) const { write_file_atomic(path, text()); }

}  // namespace talus::io
