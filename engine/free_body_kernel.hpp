#pragma once
/// Vector kernel of World::integrate for free blocks: the kick, the drift and the free rotation
/// (engine/rotation.hpp) of four (AVX2) or eight (AVX-512) consecutive blocks at once, each lane doing the scalar
/// path's operations in the same order (no FMA), so the results are bitwise those of the scalar path. A lane
/// whose block is fixed, or turns by 1e-3 rad or more in a sub-rotation (std::cos and std::sin instead of the
/// Taylor polynomials), is left untouched and reported, and the caller steps it with the scalar path. Why: the
/// scalar free rotation is compute-bound (quaternion products, divisions), about 150 ns per block.
/// The body is written once over the lane type (engine/free_body_kernel_lanes.hpp); each width has its own
/// translation unit compiled for its instruction set.
#include "engine/free_body_kernel_args.hpp"

namespace talus::engine::detail {

/// For `lanes` 0 the widest kernel this CPU runs (8 lanes with AVX-512 F and DQ, else 4 with AVX2), for 4 or 8
/// that one if the CPU runs it; nullptr if none (and for 1). `lanes_out` receives its width (0 for none).
FreeBodyKernel free_body_kernel(int lanes, int& lanes_out);

}  // namespace talus::engine::detail
