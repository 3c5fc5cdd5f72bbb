#pragma once
/// Vector kernel of the law pass for its common case: a kept sub-contact (advanced by the rigid motion of its
/// blocks, not re-detected this step) under a law with a vector form (joints::LawTraits::vector_kernel: today
/// joints::LinearCoulomb, joints/linear_coulomb_lanes.hpp), without contact damping or in-situ stress.
/// Four (AVX2) or eight (AVX-512) such sub-contacts are stepped at once: the engine's relative-motion update
/// and re-detection test, the law's vector form, and for a whole face-face pair of four the pair's force sums;
/// each lane does the scalar path's operations in the same order (no FMA), so the results are bitwise those of
/// the scalar path. A lane the law's vector form leaves is left untouched and reported, and the caller steps it
/// with the scalar path. Why: the scalar law pass runs at an IPC near the machine's limit, so its cost is its
/// instruction count, which the lanes divide (docs/engine.md, "Vector kernels").
/// The body is written once over the lane type (engine/contact_kernel_lanes.hpp); each width has its own
/// translation unit compiled for its instruction set.
#include "engine/contact_kernel_args.hpp"

namespace talus::engine::detail {

/// The kernel of the widest width that SIMD setting `lanes` runs on this CPU (core/simd/dispatch.hpp), nullptr
/// for none; `width` receives its lanes (0 for none).
KeptCoulombKernel kept_coulomb_kernel(int lanes, int& width);

}  // namespace talus::engine::detail
