// The lane kernel (core/batch_kernel_impl.hpp) for avx512f; core/CMakeLists.txt gives this file
// its instruction-set flags and -ffp-contract=off.
#define SMCTUNE_LANE_NS avx512f
#define SMCTUNE_LANE_ARCH xsimd::avx512f
#include "core/batch_kernel_impl.hpp"
