// The lane kernel (core/batch_kernel_impl.hpp) for sse2; core/CMakeLists.txt gives this file
// its instruction-set flags and -ffp-contract=off.
#define SMCTUNE_LANE_NS sse2
#define SMCTUNE_LANE_ARCH xsimd::sse2
#define SMCTUNE_LANE_REGS 1
#include "core/batch_kernel_impl.hpp"
