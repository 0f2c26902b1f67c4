// The lane kernels of this build (lane_kernels.hpp) and the public queries over them
// (batch_simulator.hpp: LaneWidth, LaneIsas, ...).
#include "core/lane_kernels.hpp"

#include <span>
#include <string>
#include <vector>

#include "core/batch_simulator.hpp"
#include "core/math.hpp"

namespace smctune {

namespace batch_detail {

// The kernels this build holds, widest first, and whether the running CPU can execute them.
std::vector<Kernel> AvailableKernels() {
  std::vector<Kernel> out;
#if defined(SMCTUNE_LANES_X86)
  __builtin_cpu_init();
#if defined(SMCTUNE_LANES_AVX512)
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq")) {
    out.push_back({"avx512x2", 16, 2, lanes::avx512x2::RunGroup, lanes::avx512x2::MathValues});
    out.push_back({"avx512", 8, 1, lanes::avx512::RunGroup, lanes::avx512::MathValues});
  }
#endif
#if defined(SMCTUNE_LANES_AVX2)
  if (__builtin_cpu_supports("avx2")) {
    out.push_back({"avx2x2", 8, 2, lanes::avx2x2::RunGroup, lanes::avx2x2::MathValues});
    out.push_back({"avx2", 4, 1, lanes::avx2::RunGroup, lanes::avx2::MathValues});
  }
#endif
  out.push_back({"sse2", 2, 1, lanes::sse2::RunGroup, lanes::sse2::MathValues});
#else
  out.push_back({"portable", SMCTUNE_LANES_PORTABLE_WIDTH, 1, lanes::portable::RunGroup,
                 lanes::portable::MathValues});
#endif
  return out;
}

const Kernel& ChooseKernel(const std::string& isa) {
  static const std::vector<Kernel> all = AvailableKernels();
  if (isa.empty()) return all.front();
  for (const Kernel& k : all)
    if (isa == k.name) return k;
  std::string names;
  for (const Kernel& k : all) names += (names.empty() ? "" : ", ") + std::string(k.name);
  throw InputError("lane instruction set \"" + isa + "\" is not one of this CPU's: " + names);
}

}  // namespace batch_detail

using batch_detail::AvailableKernels;
using batch_detail::ChooseKernel;
using batch_detail::Kernel;
using lanes::kMaxLanes;

int LaneWidth(const std::string& isa) { return ChooseKernel(isa).width; }
std::string LaneIsaName(const std::string& isa) { return ChooseKernel(isa).name; }

std::vector<double> LaneMathValues(LaneMathFn fn, std::span<const double> x,
                                   const std::string& isa) {
  const Kernel& k = ChooseKernel(isa);
  std::vector<double> in(x.begin(), x.end()), out;
  in.resize((in.size() + kMaxLanes - 1) / kMaxLanes * kMaxLanes, 0.0);
  out.resize(in.size());
  k.math(static_cast<int>(fn), in.data(), out.data(), static_cast<long>(in.size()));
  out.resize(x.size());
  return out;
}

std::vector<std::string> LaneIsas() {
  std::vector<std::string> out;
  for (const Kernel& k : AvailableKernels()) out.emplace_back(k.name);
  return out;
}

std::string LaneIsaFor(std::size_t runs) {
  static const std::vector<Kernel> all = AvailableKernels();  // widest first
  const Kernel* pick = &all.front();
  for (const Kernel& k : all)
    if (static_cast<std::size_t>(k.width) >= runs) pick = &k;
  return pick->name;
}

}  // namespace smctune
