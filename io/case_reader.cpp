#include "io/case_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

namespace talus::io {

namespace {
std::string num(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}
std::string type_name(const TomlValue& v) {
  std::ostringstream s;
  s << v.type();
  return s.str();
}
}  // namespace

std::string Range::describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return std::string("a number in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
  if (has_lo) return std::string("a number ") + (lo_open ? "> " : ">= ") + num(lo);
  if (has_hi) return std::string("a number ") + (hi_open ? "< " : "<= ") + num(hi);
  return "a finite number";
}

int line_of(const TomlValue& v) {
  const toml::source_location loc = v.location();
  const auto& fn = loc.file_name();
  if (fn.empty() || fn == "unknown file") return 0;
  return static_cast<int>(loc.line());
}

CaseTable CaseTable::root(const TomlValue& doc, std::string file) {
  if (!doc.is_table()) throw InputError(file, 0, "", "the case file must be a TOML table");
  return CaseTable(&doc, std::move(file), "");
}

bool CaseTable::has(const std::string& key) const { return value_->as_table().count(key) != 0; }

int CaseTable::line() const {
  int l = line_of(*value_);
  if (l > 0) return l;
  for (const auto& [k, v] : value_->as_table()) {
    (void)k;
    if (int lv = line_of(v); lv > 0) return lv;
  }
  return 0;
}

InputError CaseTable::error(const std::string& key, const std::string& what) const {
  int l = 0;
  if (auto it = value_->as_table().find(key); it != value_->as_table().end()) l = line_of(it->second);
  if (l == 0) l = line();
  return InputError(file_, l, dotted(key), what);
}

const TomlValue* CaseTable::find(const std::string& key) {
  used_.insert(key);
  const auto& t = value_->as_table();
  auto it = t.find(key);
  return it == t.end() ? nullptr : &it->second;
}

double CaseTable::as_number(const TomlValue& v, const std::string& key) const {
  if (v.is_floating()) return v.as_floating();
  if (v.is_integer()) return static_cast<double>(v.as_integer());
  throw error(key, "expected a number, got " + type_name(v));
}

double CaseTable::number(const std::string& key, double fallback, Range r) {
  const TomlValue* v = find(key);
  if (!v) return fallback;
  const double x = as_number(*v, key);
  if (!r.contains(x)) throw error(key, "expected " + r.describe() + ", got " + num(x));
  return x;
}

double CaseTable::number(const std::string& key, Range r) {
  if (!has(key)) throw error(key, "missing; expected " + r.describe());
  return number(key, 0.0, r);
}

std::int64_t CaseTable::integer(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) {
  const TomlValue* v = find(key);
  if (!v) return fallback;
  if (!v->is_integer()) throw error(key, "expected an integer, got " + type_name(*v));
  const std::int64_t x = v->as_integer();
  if (x < lo || x > hi)
    throw error(
        key,
        "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(x));
  return x;
}

std::int64_t CaseTable::integer(const std::string& key, std::int64_t lo, std::int64_t hi) {
  if (!has(key))
    throw error(key, "missing; expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return integer(key, 0, lo, hi);
}

bool CaseTable::boolean(const std::string& key, bool fallback) {
  const TomlValue* v = find(key);
  if (!v) return fallback;
  if (!v->is_boolean()) throw error(key, "expected true or false, got " + type_name(*v));
  return v->as_boolean();
}

std::string CaseTable::string(const std::string& key, const std::string& fallback) {
  const TomlValue* v = find(key);
  if (!v) return fallback;
  if (!v->is_string()) throw error(key, "expected a string, got " + type_name(*v));
  return v->as_string().str;
}

std::string CaseTable::string(const std::string& key) {
  if (!has(key)) throw error(key, "missing; expected a string");
  return string(key, "");
}

std::string CaseTable::choice(const std::string& key, const std::string& fallback,
                              const std::vector<std::string>& choices) {
  const std::string s = string(key, fallback);
  for (const auto& c : choices)
    if (s == c) return s;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
  throw error(key, "expected one of " + list + ", got \"" + s + "\"");
}

Vec3 CaseTable::vec3(const std::string& key, const Vec3& fallback) {
  const TomlValue* v = find(key);
  if (!v) return fallback;
  if (!v->is_array() || v->as_array().size() != 3) throw error(key, "expected an array of 3 numbers [x, y, z]");
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    out[i] = as_number(v->as_array()[i], key);
    if (!std::isfinite(out[i])) throw error(key, "expected finite numbers, got " + num(out[i]));
  }
  return out;
}

Vec3 CaseTable::vec3(const std::string& key) {
  if (!has(key)) throw error(key, "missing; expected an array of 3 numbers [x, y, z]");
  return vec3(key, Vec3::Zero());
}

std::vector<double> CaseTable::numbers(const std::string& key, std::size_t min_size, Range r) {
  const TomlValue* v = find(key);
  std::vector<double> out;
  if (!v) {
    if (min_size > 0)
      throw error(key, "missing; expected an array of at least " + std::to_string(min_size) + " numbers");
    return out;
  }
  if (!v->is_array()) throw error(key, "expected an array of numbers, got " + type_name(*v));
  for (const auto& e : v->as_array()) {
    const double x = as_number(e, key);
    if (!r.contains(x)) throw error(key, "expected each entry to be " + r.describe() + ", got " + num(x));
    out.push_back(x);
  }
  if (out.size() < min_size)
    throw error(key, "expected at least " + std::to_string(min_size) + " numbers, got " + std::to_string(out.size()));
  return out;
}

std::vector<Vec3> CaseTable::vec3s(const std::string& key, std::size_t min_size) {
  const TomlValue* v = find(key);
  std::vector<Vec3> out;
  if (!v) {
    if (min_size > 0)
      throw error(key,
                  "missing; expected an array of at least " + std::to_string(min_size) + " points [[x, y, z], ...]");
    return out;
  }
  if (!v->is_array()) throw error(key, "expected an array of points [[x, y, z], ...]");
  for (const auto& e : v->as_array()) {
    if (!e.is_array() || e.as_array().size() != 3) throw error(key, "expected each entry to be a point [x, y, z]");
    Vec3 p;
    for (int i = 0; i < 3; ++i) {
      p[i] = as_number(e.as_array()[i], key);
      if (!std::isfinite(p[i])) throw error(key, "expected finite coordinates");
    }
    out.push_back(p);
  }
  if (out.size() < min_size)
    throw error(key, "expected at least " + std::to_string(min_size) + " points, got " + std::to_string(out.size()));
  return out;
}

std::vector<std::string> CaseTable::strings(const std::string& key, const std::vector<std::string>& fallback) {
  const TomlValue* v = find(key);
  if (!v) return fallback;
  if (!v->is_array()) throw error(key, "expected an array of strings, got " + type_name(*v));
  std::vector<std::string> out;
  for (const auto& e : v->as_array()) {
    if (!e.is_string()) throw error(key, "expected an array of strings");
    out.push_back(e.as_string().str);
  }
  return out;
}

std::optional<CaseTable> CaseTable::table(const std::string& key) {
  const TomlValue* v = find(key);
  if (!v) return std::nullopt;
  if (!v->is_table()) throw error(key, "expected a table [" + dotted(key) + "], got " + type_name(*v));
  return CaseTable(v, file_, dotted(key));
}

std::vector<CaseTable> CaseTable::tables(const std::string& key) {
  const TomlValue* v = find(key);
  std::vector<CaseTable> out;
  if (!v) return out;
  if (!v->is_array()) throw error(key, "expected an array of tables [[" + dotted(key) + "]], got " + type_name(*v));
  std::size_t i = 0;
  for (const auto& e : v->as_array()) {
    if (!e.is_table()) throw error(key, "expected an array of tables [[" + dotted(key) + "]]");
    out.push_back(CaseTable(&e, file_, dotted(key) + "[" + std::to_string(i++) + "]"));
  }
  return out;
}

void CaseTable::finish() const {
  for (const auto& [k, v] : value_->as_table()) {
    if (used_.count(k)) continue;
    const int l = line_of(v);
    throw InputError(file_, l ? l : line(), dotted(k), "unknown key (not part of the case schema; see docs/cases.md)");
  }
}

namespace {
/// What makes a text unfit for toml11, found before toml11 runs: the line (1-based) and what is wrong.
struct TextFault {
  int line = 0;
  std::string what;
};

// toml11 parses nested arrays and inline tables recursively, so a file nested thousands deep would
// overflow the stack. Case files never need more than a few levels: refuse deeper nesting up front.
constexpr int kMaxNesting = 64;
std::optional<TextFault> find_deep_nesting(const std::string& text) {
  int depth = 0, line = 1;
  char quote = 0;
  bool comment = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      comment = false;
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (c == '\\' && quote == '"') ++i;
      else if (c == quote) quote = 0;
      continue;
    }
    if (c == '#') comment = true;
    else if (c == '"' || c == '\'') quote = c;
    else if (c == '[' || c == '{') {
      if (++depth > kMaxNesting)
        return TextFault{line,
                         "arrays or inline tables nested more than " + std::to_string(kMaxNesting) + " levels deep"};
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
  return std::nullopt;
}

// TOML text is UTF-8. toml11 (3.7) reads past its buffer when a literal string holds an invalid
// sequence (its error path rewinds an iterator into another buffer; found by fuzz_case_parser), so
// invalid UTF-8 is refused here, with its line and column, before toml11 sees it. Rules: RFC 3629,
// section 4 (no overlong forms, no surrogates, nothing above U+10FFFF).
std::optional<TextFault> find_invalid_utf8(const std::string& text) {
  int line = 1;
  std::size_t line_start = 0;
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = byte(i);
    if (c < 0x80) {
      if (c == '\n') {
        ++line;
        line_start = i + 1;
      }
      ++i;
      continue;
    }
    // Length of the sequence and the allowed range of its second byte.
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) n = 2;
    else if (c == 0xE0) n = 3, lo = 0xA0;
    else if (c == 0xED) n = 3, hi = 0x9F;
    else if (c >= 0xE1 && c <= 0xEF) n = 3;
    else if (c == 0xF0) n = 4, lo = 0x90;
    else if (c >= 0xF1 && c <= 0xF3) n = 4;
    else if (c == 0xF4) n = 4, hi = 0x8F;
    bool valid = n > 0 && i + n <= text.size();
    for (std::size_t k = 1; valid && k < n; ++k) {
      const unsigned char b = byte(i + k);
      valid = k == 1 ? (b >= lo && b <= hi) : (b >= 0x80 && b <= 0xBF);
    }
    if (!valid) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(c));
      return TextFault{line,
                       "not valid TOML: byte " + std::string(hex) + " at column " + std::to_string(i - line_start + 1) +
                           " is not valid UTF-8 (TOML text must be UTF-8)"};
    }
    i += n;
  }
  return std::nullopt;
}

std::optional<TextFault> find_text_fault(const std::string& text) {
  if (auto f = find_invalid_utf8(text)) return f;
  return find_deep_nesting(text);
}
}  // namespace

TomlValue parse_toml_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the case file (missing or unreadable)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (const auto fault = find_text_fault(text)) throw InputError(path, fault->line, "", fault->what);
  std::istringstream parsed(text);
  try {
    return toml::parse<toml::discard_comments, std::map, std::vector>(parsed, path);
  } catch (const toml::syntax_error& e) {
    // toml11 messages carry "--> file" and the line; keep its first lines, which name line and column.
    int line = 0;
    line = static_cast<int>(e.location().line());
    std::string msg = e.what();
    throw InputError(path, line, "", "not valid TOML: " + msg);
  } catch (const std::exception& e) {
    throw InputError(path, 0, "", std::string("not valid TOML: ") + e.what());
  }
}

namespace {
// Splits "a.b[2].c" into steps: name and optional index.
struct Step {
  std::string name;
  long index = -1;
};
std::vector<Step> split_path(const std::string& path, const std::string& assignment) {
  std::vector<Step> steps;
  std::string cur;
  auto flush = [&]() {
    if (cur.empty()) throw InputError("--set", 0, path, "malformed key path in '" + assignment + "'");
    Step s;
    auto lb = cur.find('[');
    if (lb != std::string::npos) {
      auto rb = cur.find(']', lb);
      if (rb == std::string::npos || rb != cur.size() - 1)
        throw InputError("--set", 0, path, "malformed index in '" + assignment + "'");
      s.name = cur.substr(0, lb);
      try {
        s.index = std::stol(cur.substr(lb + 1, rb - lb - 1));
      } catch (...) {
        throw InputError("--set", 0, path, "malformed index in '" + assignment + "'");
      }
    } else {
      s.name = cur;
    }
    steps.push_back(s);
    cur.clear();
  };
  for (char c : path) {
    if (c == '.') flush();
    else cur += c;
  }
  flush();
  return steps;
}
}  // namespace

void apply_override(TomlValue& doc, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set", 0, "", "expected key.path=value, got '" + assignment + "'");
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  if (const auto fault = find_text_fault(text)) throw InputError("--set", 0, path, fault->what);
  TomlValue parsed;
  {
    std::istringstream s("v = " + text);
    try {
      parsed = toml::parse<toml::discard_comments, std::map, std::vector>(s, "--set").as_table().at("v");
    } catch (const std::exception&) {
      parsed = TomlValue(text);  // bare word: a string
    }
  }
  const auto steps = split_path(path, assignment);
  TomlValue* node = &doc;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Step& st = steps[i];
    if (!node->is_table())
      throw InputError("--set", 0, path, "'" + st.name + "' is inside a value that is not a table");
    auto& tab = node->as_table();
    const bool last = i + 1 == steps.size();
    if (st.index >= 0) {
      auto it = tab.find(st.name);
      if (it == tab.end() || !it->second.is_array())
        throw InputError("--set", 0, path, "'" + st.name + "' is not an array in the case");
      auto& arr = it->second.as_array();
      if (st.index >= static_cast<long>(arr.size()))
        throw InputError("--set", 0, path,
                         "index " + std::to_string(st.index) + " is out of range (array has " +
                             std::to_string(arr.size()) + " entries)");
      node = &arr[static_cast<std::size_t>(st.index)];
      if (last) *node = parsed;
    } else if (last) {
      tab[st.name] = parsed;
    } else {
      auto it = tab.find(st.name);
      if (it == tab.end()) it = tab.emplace(st.name, TomlValue(TomlValue::table_type{})).first;
      node = &it->second;
    }
  }
}

}  // namespace talus::io
