#!/usr/bin/env bash
# The batch engine's kernels are compiled for AVX2 and AVX-512 (lib/src/batch); the rest of
# marsatt for the x86-64 baseline. A template or inline function over double instantiated in a
# kernel's source is the same symbol as the baseline's copy, and the linker keeps one of the two:
# if it keeps the AVX-512 one, the baseline code calls it, and a machine without AVX-512 dies of
# an illegal instruction. This checks each linked program: every function holding a VEX or EVEX
# instruction (a mnemonic starting with v, which baseline x86-64 code never has) must be lane
# code of a wide target (xsimd::avx2, xsimd::avx512f) or one of the sensitivities' own wide runs
# (lib/src/sensitivity/loop.hpp: run_avx2, run_avx512, internal to their translation units).
#   batch_symbols.sh PROGRAM...
set -uo pipefail
fails=0
for prog in "$@"; do
  # (clang's -fsanitize=function starts each function with a jmp over 8 bytes of data, its type's
  # signature: those bytes are not instructions, and may read as a v... mnemonic; they are skipped)
  leaked=$(objdump -d --no-show-raw-insn -C "$prog" |
    awk 'function hex(h,  i, n) { n = 0; for (i = 1; i <= length(h); i++) n = n * 16 + index("0123456789abcdef", substr(h, i, 1)) - 1; return n }
         /^[0-9a-f]+ <.*>:$/ { fn = $0; start = hex($1); first = 1; skip = 0; next }
         { addr = hex(substr($1, 1, length($1) - 1)) }
         first { first = 0; if ($2 == "jmp" && hex($3) == start + 8) { skip = start + 8; next } }
         addr < skip { next }
         $2 ~ /^v[a-z]/ { if (!(fn in seen)) { seen[fn] = 1; print fn } }' |
    grep -v -e 'xsimd::avx2' -e 'xsimd::avx512f' -e 'sensitivity_detail::(anonymous namespace)::run_avx2<' \
      -e 'sensitivity_detail::(anonymous namespace)::run_avx512<')
  wide=$(objdump -d --no-show-raw-insn -C "$prog" | grep -c 'run_lanes<xsimd::avx512f>')
  if [ "$wide" -eq 0 ]; then
    echo "FAIL: $prog: no AVX-512 kernel to check against (was the batch engine built?)"
    fails=$((fails + 1))
  fi
  if [ -n "$leaked" ]; then
    echo "FAIL: $prog: baseline functions compiled for a wider target:"
    echo "$leaked" | cut -c1-200
    fails=$((fails + 1))
  fi
done
[ "$fails" -eq 0 ] && echo "batch symbols: no wide code outside the kernels"
exit "$fails"
