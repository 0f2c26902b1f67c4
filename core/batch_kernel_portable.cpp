// The lane kernel (core/batch_kernel_impl.hpp) for xsimd's default architecture, on processors
// other than x86-64 (core/CMakeLists.txt). SMCTUNE_LANES_PORTABLE_WIDTH must equal its batch size
// (2 doubles for NEON64); a static_assert checks it.
#define SMCTUNE_LANE_NS portable
#define SMCTUNE_LANE_ARCH xsimd::default_arch
#define SMCTUNE_LANE_REGS 1
#include "core/batch_kernel_impl.hpp"
static_assert(xsimd::batch<double>::size == SMCTUNE_LANES_PORTABLE_WIDTH);
