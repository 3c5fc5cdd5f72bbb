#pragma once
/// Flat byte buffers for what ranks send each other (core/comm.hpp): values of trivially copyable types,
/// strings and vectors of either, read back in the order written. Both ends are the same build on the
/// same kind of machine (one MPI job), so values travel in their native layout.
///
///   ByteWriter w;  w.put(3.5);  w.put(std::string("x"));  w.put(std::vector<int>{1, 2});
///   ByteReader r(w.bytes());  double a = r.get<double>();  auto s = r.get<std::string>();
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace talus {

using Bytes = std::vector<std::byte>;

namespace detail {
template <class T>
struct IsVector : std::false_type {};
template <class E, class A>
struct IsVector<std::vector<E, A>> : std::true_type {};
}  // namespace detail

class ByteWriter {
 public:
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void put(const T& v) { append(&v, sizeof(T)); }
  void put(const std::string& s) {
    put(std::uint64_t(s.size()));
    append(s.data(), s.size());
  }
  template <class T>
  void put(const std::vector<T>& v) {
    put(std::uint64_t(v.size()));
    if constexpr (std::is_trivially_copyable_v<T>) {
      append(v.data(), v.size() * sizeof(T));
    } else {
      for (const T& x : v) put(x);
    }
  }
  const Bytes& bytes() const { return bytes_; }
  Bytes take() { return std::move(bytes_); }

 private:
  void append(const void* p, std::size_t n) {
    const std::size_t at = bytes_.size();
    bytes_.resize(at + n);
    if (n) std::memcpy(bytes_.data() + at, p, n);
  }
  Bytes bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(std::span<const std::byte> b) : b_(b) {}
  template <class T>
  T get() {
    T v{};
    if constexpr (std::is_same_v<T, std::string>) {
      const auto n = std::size_t(get<std::uint64_t>());
      v.resize(n);
      copy(v.data(), n);
    } else if constexpr (detail::IsVector<T>::value) {
      const auto n = std::size_t(get<std::uint64_t>());
      using E = typename T::value_type;
      if constexpr (std::is_trivially_copyable_v<E>) {
        if (n > (b_.size() - at_) / (sizeof(E) ? sizeof(E) : 1)) overrun();
        v.resize(n);
        copy(v.data(), n * sizeof(E));
      } else {
        v.reserve(n);
        for (std::size_t i = 0; i < n; ++i) v.push_back(get<E>());
      }
    } else {
      static_assert(std::is_trivially_copyable_v<T>);
      copy(&v, sizeof(T));
    }
    return v;
  }
  bool done() const { return at_ == b_.size(); }

 private:
  void copy(void* p, std::size_t n) {
    if (n > b_.size() - at_) overrun();
    if (n) std::memcpy(p, b_.data() + at_, n);
    at_ += n;
  }
  [[noreturn]] static void overrun() { throw std::runtime_error("ByteReader: read past the end of a message"); }
  std::span<const std::byte> b_;
  std::size_t at_ = 0;
};

}  // namespace talus
