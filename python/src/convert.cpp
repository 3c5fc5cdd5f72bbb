#include "convert.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace talus::python {

namespace {

PyObject* g_input_error = nullptr;
PyObject* g_numerical_error = nullptr;
PyObject* g_warning = nullptr;

/// Strips the "key 'K': " that InputError puts before its text, to re-locate the message.
std::string raw_message(const InputError& e) {
  std::string what = e.what();
  const std::string prefix = "key '" + e.key() + "': ";
  if (!e.key().empty() && what.rfind(prefix, 0) == 0) return what.substr(prefix.size());
  return what;
}

std::string toml_string_literal(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

/// A Python value as TOML source text (the value of a `key=value` override).
std::string toml_literal(py::handle v, const std::string& key) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) {
    const double x = v.cast<double>();
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    std::string s = buf;
    if (s.find_first_of(".eE") == std::string::npos) s += ".0";
    return s;
  }
  if (py::isinstance<py::str>(v)) return toml_string_literal(v.cast<std::string>());
  if (py::hasattr(v, "tolist") && !py::isinstance<py::dict>(v)) return toml_literal(v.attr("tolist")(), key);
  if (py::isinstance<py::dict>(v)) {
    std::string s = "{";
    for (auto [k, x] : v.cast<py::dict>()) {
      const std::string name = py::str(k).cast<std::string>();
      s += (s.size() > 1 ? ", " : "") + toml_string_literal(name) + " = " + toml_literal(x, key + "." + name);
    }
    return s + "}";
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string s = "[";
    std::size_t i = 0;
    for (auto x : v) {
      s += (i ? ", " : "") + toml_literal(x, key + "[" + std::to_string(i) + "]");
      ++i;
    }
    return s + "]";
  }
  throw InputError("overrides", 0, key,
                   "expected a bool, int, float, str, list or dict, got " +
                       py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>());
}

}  // namespace

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return d;
    }
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& x : j) l.append(to_python(x));
      return l;
    }
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    default: return py::none();
  }
}

io::TomlValue to_toml(py::handle v, const std::string& key, const std::string& source) {
  if (py::isinstance<py::bool_>(v)) return io::TomlValue(v.cast<bool>());
  if (py::isinstance<py::int_>(v)) {
    try {
      return io::TomlValue(v.cast<std::int64_t>());
    } catch (const py::cast_error&) {
      throw InputError(source, 0, key, "integer out of the 64-bit range");
    }
  }
  if (py::isinstance<py::float_>(v)) return io::TomlValue(v.cast<double>());
  if (py::isinstance<py::str>(v)) return io::TomlValue(v.cast<std::string>());
  if (py::isinstance<py::dict>(v)) {
    io::TomlValue::table_type t;
    for (auto [k, x] : v.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k))
        throw InputError(source, 0, key, "expected string keys, got " + py::repr(k).cast<std::string>());
      const std::string name = k.cast<std::string>();
      t.emplace(name, to_toml(x, key.empty() ? name : key + "." + name, source));
    }
    return io::TomlValue(std::move(t));
  }
  if (py::hasattr(v, "tolist")) return to_toml(v.attr("tolist")(), key, source);  // numpy arrays and scalars
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    io::TomlValue::array_type a;
    std::size_t i = 0;
    for (auto x : v) a.push_back(to_toml(x, key + "[" + std::to_string(i++) + "]", source));
    return io::TomlValue(std::move(a));
  }
  const std::string type = py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>();
  throw InputError(source, 0, key,
                   v.is_none() ? std::string("expected a value, got None (TOML has no null: leave the key out)")
                               : "expected a bool, int, float, str, list or dict, got " + type);
}

std::vector<std::string> override_strings(py::handle overrides) {
  std::vector<std::string> out;
  if (overrides.is_none()) return out;
  if (py::isinstance<py::dict>(overrides)) {
    for (auto [k, v] : overrides.cast<py::dict>()) {
      const std::string key = py::str(k).cast<std::string>();
      out.push_back(key + "=" + toml_literal(v, key));
    }
    return out;
  }
  if (py::isinstance<py::str>(overrides))
    throw InputError("overrides", 0, "", "expected a list of 'key.path=value' strings or a dict, got one string");
  for (auto x : overrides) out.push_back(py::str(x).cast<std::string>());
  return out;
}

void set_input_error(const InputError& e, const std::string& fallback_file) {
  const bool relocate = e.file().empty() && !fallback_file.empty();
  const InputError located = relocate ? InputError(fallback_file, e.line(), e.key(), raw_message(e)) : e;
  py::object exc = py::reinterpret_borrow<py::object>(g_input_error)(py::str(located.what()));
  exc.attr("file") = located.file();
  exc.attr("line") = located.line();
  exc.attr("key") = located.key();
  PyErr_SetObject(g_input_error, exc.ptr());
}

void raise_input_error(const InputError& e, const std::string& fallback_file) {
  set_input_error(e, fallback_file);
  throw py::error_already_set();
}

py::handle warning_type() { return g_warning; }

void register_errors(py::module_& m) {
  const auto make = [&](const char* name, const char* doc, py::object bases) {
    PyObject* t = PyErr_NewExceptionWithDoc((std::string("talus.") + name).c_str(), doc, bases.ptr(), nullptr);
    if (!t) throw py::error_already_set();
    m.add_object(name, py::handle(t));
    return t;
  };
  PyObject* base =
      make("TalusError", "Base class of the errors Talus raises.", py::reinterpret_borrow<py::object>(PyExc_Exception));
  g_input_error = make("InputError",
                       "Bad input: a case key, a value out of range, degenerate geometry. Attributes: file (the case "
                       "file, '<dict>', '--set' or 'overrides'), line (0 when unknown), key (dotted case key, '' if "
                       "none). The message is the CLI's: file:line: key 'k': what was expected.",
                       py::make_tuple(py::handle(base), py::handle(PyExc_ValueError)));
  g_numerical_error = make("NumericalError",
                           "A detected numerical failure (instability, NaN, energy growth); the message names the "
                           "block and what to change.",
                           py::make_tuple(py::handle(base), py::handle(PyExc_ArithmeticError)));
  g_warning = make("TalusWarning", "A warning of a run (summary 'warnings'): something the user should know.",
                   py::reinterpret_borrow<py::object>(PyExc_RuntimeWarning));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      set_input_error(e, "");
    } catch (const NumericalError& e) {
      PyErr_SetString(g_numerical_error, e.what());
    }
  });
}

}  // namespace talus::python
