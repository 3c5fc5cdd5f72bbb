#pragma once
/// Errors that cross layer boundaries. Each maps to one CLI exit code:
/// InputError -> 2 (bad input), NumericalError -> 3 (detected numerical failure).
#include <stdexcept>
#include <string>

namespace talus {

/// Bad input: a case file key, a value out of range, degenerate geometry the caller supplied.
/// Carries the file, the line (0 when unknown) and the dotted key so the message can name them.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, const std::string& what)
      : std::runtime_error(format(file, line, key, what)),
        file_(std::move(file)),
        line_(line),
        key_(std::move(key)),
        message_(what) {}
  /// Error with no file context (library use); the CLI adds the file when it knows it.
  explicit InputError(const std::string& what) : InputError("", 0, "", what) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  /// The message without the file, line and key (what() has them in front).
  const std::string& message() const { return message_; }

 private:
  static std::string format(const std::string& file, int line, const std::string& key, const std::string& what) {
    std::string s;
    if (!file.empty()) s += file;
    if (line > 0) s += ":" + std::to_string(line);
    if (!s.empty()) s += ": ";
    if (!key.empty()) s += "key '" + key + "': ";
    return s + what;
  }
  std::string file_;
  int line_ = 0;
  std::string key_;
  std::string message_;
};

/// A numerical failure that was detected (instability, NaN, non-convergence when convergence was required).
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace talus
