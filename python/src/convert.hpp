#pragma once
/// Conversions shared by the binding files: JSON and TOML to and from Python objects, numpy views of
/// C++ arrays, and the Python exceptions that carry file, line and key.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/case_reader.hpp"

namespace talus::python {

namespace py = pybind11;

/// JSON value as Python objects (dict, list, str, int, float, bool, None).
py::object to_python(const nlohmann::json& j);

/// A Python value as TOML: dict -> table, list / tuple / numpy array -> array, bool, int, float, str.
/// `key` is the dotted key of the value, for the InputError (file `source`) naming an unsupported one.
io::TomlValue to_toml(py::handle value, const std::string& key, const std::string& source);

/// Overrides as `key.path=value` strings: None -> none, a list of such strings as given, a dict
/// {"key.path": value} with each value written as a TOML literal.
std::vector<std::string> override_strings(py::handle overrides);

/// A read-only numpy view of `count` rows of `cols` elements of type T (cols = 0: a 1-D array) starting
/// at `data`, rows `row_stride` bytes apart; `base` keeps the memory alive.
template <class T>
py::array view(const T* data, std::size_t count, std::size_t cols, std::size_t row_stride, py::handle base) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(count)};
  std::vector<py::ssize_t> strides{static_cast<py::ssize_t>(row_stride)};
  if (cols > 0) {
    shape.push_back(static_cast<py::ssize_t>(cols));
    strides.push_back(static_cast<py::ssize_t>(sizeof(T)));
  }
  static const T empty{};
  py::array a(py::dtype::of<T>(), shape, strides, count > 0 ? data : &empty, base);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

/// A numpy array that owns a copy of `values`, shaped (values.size() / cols, cols), or 1-D if cols = 0.
template <class T>
py::array_t<T> copy(const std::vector<T>& values, std::size_t cols = 0) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(cols > 0 ? values.size() / cols : values.size())};
  if (cols > 0) shape.push_back(static_cast<py::ssize_t>(cols));
  py::array_t<T> a(shape);
  if (!values.empty()) std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

/// Raises talus.InputError for `e` (attributes file, line, key, message); an error without a file gets
/// `fallback_file`, as the CLI prefixes the case file to such messages.
void set_input_error(const InputError& e, const std::string& fallback_file);  ///< sets it without throwing
[[noreturn]] void raise_input_error(const InputError& e, const std::string& fallback_file);

/// Registers talus.TalusError, talus.InputError (also a ValueError), talus.NumericalError (also an
/// ArithmeticError) and talus.TalusWarning, and the translators of the C++ errors.
void register_errors(py::module_& m);
/// talus.TalusWarning, for warnings.warn.
py::handle warning_type();

}  // namespace talus::python
