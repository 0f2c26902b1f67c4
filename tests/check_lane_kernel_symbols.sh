#!/bin/bash
# Usage: check_lane_kernel_symbols.sh NM OBJECT...
# The lane kernels (core/batch_kernel_<isa>.cpp, compiled with -mavx2 / -mavx512f) must define no
# code the linker could share with the baseline build: a weak inline function kept from the
# AVX-512 object would run on every CPU. Each kernel object may define only smctune::lanes::
# symbols (and the personality reference). Exit 1 naming the offending symbols.
nm_tool=$1
shift
status=0
seen=0
for o in "$@"; do
  case "$o" in
    *batch_kernel_*)
      seen=1
      bad=$("$nm_tool" -C "$o" | awk '$2 ~ /^[TWiVu]$/ && $0 !~ /smctune::lanes::|DW\.ref\.__gxx_personality/')
      if [ -n "$bad" ]; then
        echo "$o defines shared symbols: $bad"
        status=1
      fi
      ;;
  esac
done
[ "$seen" = 1 ] || { echo "no lane kernel objects given"; exit 1; }
exit $status
