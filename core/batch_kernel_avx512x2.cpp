// The lane kernel (core/batch_kernel_impl.hpp) for AVX-512 F, CD, BW and DQ (xsimd's avx512dq), two
// registers per value (16 lanes); core/CMakeLists.txt gives this file its instruction-set flags and
// -ffp-contract=off.
#define SMCTUNE_LANE_NS avx512x2
#define SMCTUNE_LANE_ARCH xsimd::avx512dq
#define SMCTUNE_LANE_REGS 2
#include "core/batch_kernel_impl.hpp"
