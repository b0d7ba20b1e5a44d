#!/usr/bin/env bash
# The per-target lane kernels (plants/src/lanes/dynamics_<target>.cpp, toolkit/src/lanes/
# kernel_<target>.cpp) are compiled with AVX2 / AVX-512 flags. Any code they define that another
# translation unit may also define (an inline function of a shared header: std, Eigen, xsimd's
# non-template helpers) is merged by the linker, which may keep the AVX-512 copy for a baseline
# caller: a fault on a CPU without AVX-512. So every function symbol such an object defines must
# belong to its own target (carry its tag or architecture in the name).
#   tests/lanes_symbols.sh <static library>...
set -euo pipefail
status=0
for lib in "$@"; do
  for target in sse2 avx2 avx512; do
    case $target in
      sse2) marker='Sse2Tag|xsimd::sse2|_sse2' ;;
      avx2) marker='Avx2Tag|xsimd::avx2|_avx2' ;;
      avx512) marker='Avx512Tag|xsimd::avx512|_avx512' ;;
    esac
    members=$(ar t "$lib" | grep -E "_${target}\.cpp\.o$" || true)
    for m in $members; do
      found=1
      # T/W: code defined here (strong or weak); data symbols are not executed.
      bad=$(nm -C --defined-only "$lib" 2>/dev/null | awk -v m="$m:" '$0 == "" {next} /:$/ {cur = $0; next} cur == m' |
            grep -E ' [TtWw] ' | grep -vE " [tw] |$marker" || true)
      if [ -n "$bad" ]; then
        echo "lanes_symbols: $lib($m) defines code shared with other translation units:" >&2
        echo "$bad" >&2
        status=1
      fi
    done
  done
done
[ "${found:-0}" = 1 ] || { echo "lanes_symbols: no per-target objects found in $*" >&2; exit 1; }
exit $status
