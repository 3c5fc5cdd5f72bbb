#pragma once
/// Turns libFuzzer bytes into the numbers the geometry targets need. Coordinates are drawn mostly from
/// a coarse grid (so duplicate, collinear and coplanar points are frequent), sometimes from raw bit
/// patterns (any double, subnormals included) and sometimes from a table of hostile values (NaN, +-inf,
/// 1e300, 1e-300, -0).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

#include "core/types.hpp"

namespace talus::fuzz {

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  /// Integer in [lo, hi].
  int integer(int lo, int hi) { return lo + int(byte() % unsigned(hi - lo + 1)); }
  /// Value in [0, 1] from two bytes.
  double unit() {
    const unsigned lo = byte(), hi = byte();  // two statements' worth of order: low byte first
    return double(lo | (hi << 8)) / 65535.0;
  }
  /// Three draws in the order x, y, z. Function arguments and the operands of | have no evaluation
  /// order in C++ (GCC took them right to left, clang left to right), so an input decoded with
  /// Vec3(draw(), draw(), draw()) was another case in the GCC replay than in the clang fuzzer.
  template <class Draw>
  Vec3 vec3_of(Draw draw) {
    const double x = draw();
    const double y = draw();
    const double z = draw();
    return {x, y, z};
  }
  /// Any double: grid value, raw bits or a hostile constant.
  double number() {
    const std::uint8_t sel = byte();
    if (sel < 200) return (double(sel) - 100.0) / 8.0;  // grid of 1/8 in [-12.5, 12.4]
    if (sel < 240) {
      std::uint64_t bits = 0;
      for (int i = 0; i < 8; ++i) bits |= std::uint64_t(byte()) << (8 * i);
      double x;
      std::memcpy(&x, &bits, sizeof x);
      return x;
    }
    static constexpr double kHostile[] = {std::numeric_limits<double>::quiet_NaN(),
                                          std::numeric_limits<double>::infinity(),
                                          -std::numeric_limits<double>::infinity(),
                                          1e300,
                                          -1e300,
                                          1e-300,
                                          -0.0,
                                          1e-12,
                                          1e12,
                                          std::numeric_limits<double>::denorm_min(),
                                          std::numeric_limits<double>::max(),
                                          0.5 + 1e-15,
                                          1.0 - 1e-16,
                                          1e150,
                                          -1e-9,
                                          3.0};
    return kHostile[(sel - 240) % 16];
  }
  Vec3 vec3() {
    const double x = number(), y = number(), z = number();
    return {x, y, z};
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// What fail() does besides printing: nullptr = abort (libFuzzer records the input as a crash). The
/// regression tests (tests/reliability) install a handler that throws, so a broken invariant fails the
/// test instead of killing the test program. A handler must not return.
inline void (*failure_handler)(const std::string& message) = nullptr;

/// Reports a broken invariant.
[[noreturn]] inline void fail(const char* what, const std::string& detail = {}) {
  const std::string message = std::string("INVARIANT VIOLATED: ") + what + " " + detail;
  std::fprintf(stderr, "%s\n", message.c_str());
  if (failure_handler) failure_handler(message);
  std::abort();
}

}  // namespace talus::fuzz
