#!/bin/bash
# Usage: check_lane_kernel_symbols.sh NM OBJECT...
# The lane kernels (core/batch_kernel_<isa>.cpp, compiled with -mavx2 / -mavx512f and its extensions) must define no
# code the linker could share with the baseline build: a weak inline function kept from the
# AVX-512 object would run on every CPU. Each kernel object may define only smctune::lanes::
# symbols, the personality reference, and instances whose name carries the kernel's own xsimd
# architecture type (e.g. std::vector<xsimd::batch<double, xsimd::avx2>> in the AVX2 object:
# unoptimised and sanitizer builds keep such instances out of line; no other object can define
# a symbol of that name, so the linker cannot hand it to another CPU's path). Exit 1 naming the
# offending symbols.
nm_tool=$1
shift
status=0
seen=0
for o in "$@"; do
  case "$o" in
    *batch_kernel_*)
      seen=1
      case "$o" in
        *batch_kernel_avx512*) arch='xsimd::avx512' ;; # avx512dq and the archs it builds on
        *batch_kernel_avx2*) arch='xsimd::avx2' ;;
        *batch_kernel_sse2*) arch='xsimd::sse2' ;;
        *) arch='smctune::lanes::' ;;
      esac
      bad=$("$nm_tool" -C "$o" | awk -v arch="$arch" '$2 ~ /^[TWiVu]$/ && $0 !~ /smctune::lanes::|DW\.ref\.__gxx_personality/ && index($0, arch) == 0')
      if [ -n "$bad" ]; then
        echo "$o defines shared symbols: $bad"
        status=1
      fi
      ;;
  esac
done
[ "$seen" = 1 ] || { echo "no lane kernel objects given"; exit 1; }
exit $status
