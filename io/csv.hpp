#pragma once
/// CSV output for time series and other tables of numbers.
///
///   io::CsvTable t({"time_s", "kinetic_energy_J"});
///   t.add_row({0.0, 1.5});
///   t.write(out_dir / "energy.csv");   // atomic; call again whenever rows were added
#include <filesystem>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

namespace talus::io {

/// The comma-separated cells of one line of an input CSV, each stripped of blanks and '\r' at both ends
/// (no quoting: the input tables Talus reads hold numbers and simple labels).
std::vector<std::string> split_csv_cells(const std::string& line);

/// A table of numbers with named columns. Written as RFC 4180 CSV: one header line with the column
/// names (quoted when they contain a comma, quote or line break), then one line per row; numbers in
/// the shortest form that reads back to the same double; NaN as "nan", infinities as "inf" / "-inf".
class CsvTable {
 public:
  /// Column names; at least one. Put the unit in the name ("time_s", "displacement_m").
  explicit CsvTable(std::vector<std::string> columns);

  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return data_.size() / columns_.size(); }

  /// Appends one row. Throws std::invalid_argument if it does not have one value per column.
  void add_row(std::span<const double> values);
  void add_row(std::initializer_list<double> values) {
    add_row(std::span<const double>(values.begin(), values.size()));
  }

  /// Value at `row`, `column`.
  double at(std::size_t row, std::size_t column) const { return data_[row * columns_.size() + column]; }
  /// One column as a vector (e.g. for a chart). Throws std::out_of_range for an unknown name.
  std::vector<double> column(std::size_t index) const;
  std::vector<double> column(const std::string& name) const;

  /// The CSV text.
  std::string text() const;
  /// Writes text() to `path` atomically (temporary file + rename; see io/atomic_file.hpp).
  void write(const std::filesystem::path& path) const;

 private:
  std::vector<std::string> columns_;
  std::vector<double> data_;  ///< row-major
};

}  // namespace talus::io
