// The lane kernel (core/batch_kernel_impl.hpp) for AVX2, two registers per value (8 lanes);
// core/CMakeLists.txt gives this file its instruction-set flags and -ffp-contract=off.
#define SMCTUNE_LANE_NS avx2x2
#define SMCTUNE_LANE_ARCH xsimd::avx2
#define SMCTUNE_LANE_REGS 2
#include "core/batch_kernel_impl.hpp"
