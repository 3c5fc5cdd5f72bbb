#pragma once
/// Reading case files: a view of one TOML table that knows its file and dotted path, hands out typed,
/// range-checked values, and reports any key it was never asked for. Every error is an InputError that
/// names the file, the line and the key, and says what was expected.
///
///   CaseTable t = CaseTable::root(doc, "slope.toml");
///   double rho = t.number("density", 2600.0, Range::positive());
///   t.finish();  // unknown keys -> error
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <toml.hpp>

#include "core/error.hpp"
#include "core/types.hpp"

namespace talus::io {

/// Allowed interval for a number; open or closed at either end.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  static Range any() { return {}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range half_open(double a, double b) { return {a, b, false, true}; }  ///< [a, b)
  static Range open(double a, double b) { return {a, b, true, true}; }
  bool contains(double x) const {
    return !(x < lo || (lo_open && x == lo) || x > hi || (hi_open && x == hi) || std::isnan(x));
  }
  std::string describe() const;
};

using TomlValue = toml::basic_value<toml::discard_comments, std::map, std::vector>;

class CaseTable {
 public:
  /// View of the document root. `file` is the name used in messages.
  static CaseTable root(const TomlValue& doc, std::string file);

  bool has(const std::string& key) const;
  /// Dotted path of this table ("" for root, "joint_set[2]" for an array element).
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  /// Line of this table's header, or of its first key (0 if unknown).
  int line() const;

  double number(const std::string& key, double fallback, Range r = Range::any());
  double number(const std::string& key, Range r = Range::any());  ///< required
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi);
  std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi);  ///< required
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback);
  std::string string(const std::string& key);  ///< required
  /// A string that must be one of `choices`.
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& choices);
  Vec3 vec3(const std::string& key, const Vec3& fallback);
  Vec3 vec3(const std::string& key);  ///< required
  /// Array of numbers, each in `r`; `min_size` entries at least.
  std::vector<double> numbers(const std::string& key, std::size_t min_size = 0, Range r = Range::any());
  /// Array of 3-vectors ([[x,y,z], ...]).
  std::vector<Vec3> vec3s(const std::string& key, std::size_t min_size = 0);
  std::vector<std::string> strings(const std::string& key, const std::vector<std::string>& fallback);

  /// Sub-table `key`, if present (error if present but not a table).
  std::optional<CaseTable> table(const std::string& key);
  /// Array of tables `[[key]]` (empty if absent).
  std::vector<CaseTable> tables(const std::string& key);

  /// Marks `key` as known without reading it (for keys another reader handles).
  void accept(const std::string& key) { used_.insert(key); }
  /// Error naming the first key that was never read: an unknown key (typo, misplaced table).
  void finish() const;

  /// An InputError located at `key` of this table (line of that key if present, else of the table).
  InputError error(const std::string& key, const std::string& what) const;
  /// The raw value (for --set and echoing the resolved case).
  const TomlValue& value() const { return *value_; }

 private:
  CaseTable(const TomlValue* v, std::string file, std::string path)
      : value_(v), file_(std::move(file)), path_(std::move(path)) {}
  const TomlValue* find(const std::string& key);  // marks used; nullptr if absent
  std::string dotted(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  double as_number(const TomlValue& v, const std::string& key) const;

  const TomlValue* value_;
  std::string file_;
  std::string path_;
  std::set<std::string> used_;
};

/// Line of a TOML value in its file (0 if unknown, e.g. for values set on the command line).
int line_of(const TomlValue& v);

/// Parses a TOML file; syntax errors become InputError naming the file and line.
TomlValue parse_toml_file(const std::string& path);

/// Applies `key.path=value` (value in TOML syntax; bare words are taken as strings) to `doc`, creating
/// tables on the way. Array elements are addressed as `name[i]` ("joint_set[0].spacing=2").
void apply_override(TomlValue& doc, const std::string& assignment);

}  // namespace talus::io
