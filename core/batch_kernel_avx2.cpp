// The lane kernel (core/batch_kernel_impl.hpp) for avx2; core/CMakeLists.txt gives this file
// its instruction-set flags and -ffp-contract=off.
#define SMCTUNE_LANE_NS avx2
#define SMCTUNE_LANE_ARCH xsimd::avx2
#define SMCTUNE_LANE_REGS 1
#include "core/batch_kernel_impl.hpp"
