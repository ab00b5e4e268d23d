#!/usr/bin/env bash
# The house, drawn from the includes: fronts (apps/, python/, benchmarks/, web/) -> the studies library
# (lib/studies, lib/include/marsatt/studies) -> the physics core (lib/src, lib/include/marsatt),
# nothing back. The core and the studies print nothing, run no program and know no MPI.
#   house_test.sh SOURCE_DIR
set -uo pipefail
cd "$1" || exit 2
source tests/lib.sh
core=(lib/src lib/include/marsatt/*.hpp lib/include/marsatt/integrators)
studies=(lib/studies lib/include/marsatt/studies)
# includes of the form "x.hpp" that name a file of apps/ (the fronts' own headers)
apps_headers=$(cd apps && ls ./*.hpp | sed 's|^\./||' | paste -sd'|')
hits() { grep -rnE "$1" "${@:2}" --include='*.cpp' --include='*.hpp' 2> /dev/null; }

out=$(hits '#include *"marsatt/studies/' "${core[@]}") && fail "the core includes the studies: $out"
out=$(hits "#include *\"($apps_headers)\"" "${core[@]}" "${studies[@]}" python benchmarks web) &&
  fail "apps/ headers included outside apps/: $out"
out=$(hits '#include *<(mpi\.h|CLI/)' "${core[@]}" "${studies[@]}" python benchmarks web) &&
  fail "MPI or the CLI's parser outside apps/: $out"
# printing and running programs: stdout/stderr writes, popen/system, gnuplot
out=$(hits '(std::(cout|cerr|clog)|[^n]printf *\(|fputs|\bputs *\(|popen|std::system *\(|gnuplot)' "${core[@]}" "${studies[@]}" |
      grep -v '^[^:]*:[0-9]*: *//') && fail "the core or the studies print or run a program: $out"
# the build says the same: python and benchmarks link the studies, not the CLI's parts
out=$(grep -n 'marsatt_cli_parts\|marsatt_app' python/CMakeLists.txt benchmarks/CMakeLists.txt web/CMakeLists.txt) &&
  fail "a front other than the CLI links the CLI's library: $out"

if [ "$fails" -ne 0 ]; then echo "$fails house check(s) failed"; exit 1; fi
echo "the house holds: fronts -> studies -> core"
