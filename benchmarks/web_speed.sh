#!/usr/bin/env bash
# The web page against the native CLI: a full validation of the 6500 s mission's independent
# solutions (benchmarks/validate_cases.sh), consistent and with one to three slips, timed in
# headless chromium from the drop to the result beside the CLI's whole process, in one run
# (benchmarks/web_speed.mjs); and what the page loads, compressed. Prints the table and saves it.
#   benchmarks/web_speed.sh [BUILD_DIR (build)] [SITE (build-web/site)] [OUT (docs/results/web_speed.txt)] [ROUNDS (5)]
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=benchmarks/machine.sh
source benchmarks/machine.sh
build=${1:-build}
site=${2:-build-web/site}
out=${3:-docs/results/web_speed.txt}
rounds=${4:-5}
bin=$build/apps/marsatt
[ -x "$bin" ] || { echo "benchmarks/web_speed.sh: $bin is not built (scripts/dev build)" >&2; exit 2; }
[ -f "$site/index.html" ] || { echo "benchmarks/web_speed.sh: no site in $site (scripts/web)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=benchmarks/validate_cases.sh
source benchmarks/validate_cases.sh
make_validate_cases "$tmp"
args=()
for k in "${!cases[@]}"; do args+=("${cases[$k]%%|*}=$tmp/$k.csv"); done
node benchmarks/web_speed.mjs "$site" "$bin" "$rounds" "${args[@]}" > "$tmp/result.json"
"$python" - "$tmp/result.json" "$rounds" "$(machine_line)" "$(build_type "$build")" > "$tmp/table" <<'PY'
import json, sys, datetime
r = json.load(open(sys.argv[1]))
print(f"# the web page against the native CLI: benchmarks/web_speed.sh ({datetime.date.today()}), median of {sys.argv[2]} rounds")
print(sys.argv[3])
print(f"# native build: {sys.argv[4]}; the page: WebAssembly (emscripten, -O3), headless chromium {r['chromium']}, one worker")
print(f"# the page loads {r['site']['gz'] / 1e6:.2f} MB compressed (gzip -9; {r['site']['raw'] / 1e6:.2f} MB raw) and is ready {r['load_s']:.2f} s after it is opened")
print(f"# a fresh page's first result, the last file below dropped as soon as the page is ready: {r['first_s']:.2f} s after the drop")
print("# CLI: its whole process (1 core: taskset -c 0); page: from the drop to the result shown; module: marsatt's validate in it")
print(f"{'trajectory (6501 samples)':<66} {'CLI [s]':>8} {'1 core':>7} {'page [s]':>9} {'module':>7} {'page/CLI':>9} {'module/1 core':>14}  verdict")
for c in r["results"]:
    print(f"{c['label']:<66} {c['cli_s']:8.3f} {c['cli_one_core_s']:7.3f} {c['page_s']:9.3f} {c['module_s']:7.3f} "
          f"{c['page_s'] / c['cli_s']:9.2f} {c['module_s'] / c['cli_one_core_s']:14.2f}  {c['verdict']}")
PY
cat "$tmp/table"
mkdir -p "$(dirname "$out")"
mv "$tmp/table" "$out"
