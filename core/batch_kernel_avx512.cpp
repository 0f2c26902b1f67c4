// The lane kernel (core/batch_kernel_impl.hpp) for AVX-512F; core/CMakeLists.txt gives this file
// its instruction-set flags and -ffp-contract=off.
#define SMCTUNE_LANE_NS avx512
#define SMCTUNE_LANE_ARCH xsimd::avx512f
#include "core/batch_kernel_impl.hpp"
