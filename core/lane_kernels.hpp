#pragma once
// Internal to the lane-batched simulator: the kernels this build holds (one per instruction
// set, core/batch_kernel_*.cpp) and the choice among those the running CPU executes.

#include <string>
#include <vector>

#include "core/batch_kernel.hpp"

namespace smctune::batch_detail {

using KernelFn = void (*)(const lanes::GroupSetup&, lanes::Host&, bool*);
using MathFn = void (*)(int, const double*, double*, long);

struct Kernel {
  const char* name;
  int width;
  int regs;  ///< registers per value (SMCTUNE_LANE_REGS)
  KernelFn fn;
  MathFn math;
};

/// The kernels this build holds that the running CPU can execute, widest first.
std::vector<Kernel> AvailableKernels();
/// The kernel named isa ("" for the widest); throws InputError for another name.
const Kernel& ChooseKernel(const std::string& isa);

}  // namespace smctune::batch_detail
