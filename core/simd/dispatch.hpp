#pragma once
/// The one SIMD setting of Talus and the choice of a vector kernel's width from it. One value governs every
/// vector kernel of a run (the narrow phase's Gauss-map test, the law pass, the integrator; docs/engine.md,
/// "Vector kernels"); every kernel is bitwise its scalar path, so the setting changes only the speed:
///   0 (kWidest)  every kernel at the widest width this CPU runs (the default);
///   1 (kScalar)  the scalar path everywhere;
///   4 or 8       only the kernels of that width, where the CPU runs it, and the scalar path for the others
///                (a kernel written for 4 lanes only runs scalar under 8).
/// A kernel of 4 lanes needs AVX2, one of 8 lanes AVX-512 F and DQ.
///
/// Include this header only in units compiled without ISA flags: its inline functions must not be emitted
/// with AVX instructions (core/simd/avx2.hpp says why).
#include <string>

#include "core/error.hpp"

namespace talus::simd {

inline constexpr int kWidest = 0;  ///< the widest width the CPU runs
inline constexpr int kScalar = 1;  ///< the scalar path only

/// True for a valid setting: 0, 1, 4 or 8.
constexpr bool valid_lanes(int lanes) { return lanes == kWidest || lanes == kScalar || lanes == 4 || lanes == 8; }

/// Throws InputError naming `what` (e.g. "simd lanes") unless `lanes` is a valid setting.
inline void check_lanes(int lanes, const std::string& what = "simd lanes") {
  if (!valid_lanes(lanes))
    throw InputError(what + " must be 0 (the widest the CPU runs), 1 (the scalar path), 4 or 8, got " +
                     std::to_string(lanes));
}

/// The vector widths a CPU runs.
struct Cpu {
  bool avx2 = false;    ///< 4 lanes of double
  bool avx512 = false;  ///< 8 lanes of double (AVX-512 F and DQ)
  constexpr bool runs(int width) const { return (width == 4 && avx2) || (width == 8 && avx512); }
  constexpr int widest() const { return avx512 ? 8 : avx2 ? 4 : 0; }
};

/// The CPU this process runs on.
inline const Cpu& host_cpu() {
  static const Cpu cpu{__builtin_cpu_supports("avx2") != 0,
                       __builtin_cpu_supports("avx512f") != 0 && __builtin_cpu_supports("avx512dq") != 0};
  return cpu;
}

/// True if a kernel of `width` lanes runs under setting `lanes` on `cpu`.
constexpr bool runs(int lanes, int width, const Cpu& cpu) {
  return (lanes == kWidest || lanes == width) && cpu.runs(width);
}
inline bool runs(int lanes, int width) { return runs(lanes, width, host_cpu()); }

/// The width of a kernel written for 8 and 4 lanes under setting `lanes` on `cpu`: the widest of the two it
/// may run, 0 for none (the scalar path).
constexpr int widest(int lanes, const Cpu& cpu) { return runs(lanes, 8, cpu) ? 8 : runs(lanes, 4, cpu) ? 4 : 0; }
inline int widest(int lanes) { return widest(lanes, host_cpu()); }

/// The kernel of a family with an 8- and a 4-lane form to run under setting `lanes` (nullptr: the scalar
/// path); `width` receives its lanes (0 for none).
template <class Kernel>
Kernel pick(int lanes, int& width, Kernel avx512, Kernel avx2) {
  width = widest(lanes);
  return width == 8 ? avx512 : width == 4 ? avx2 : nullptr;
}

}  // namespace talus::simd
