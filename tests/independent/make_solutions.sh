#!/usr/bin/env bash
# The independent solutions validate is tested against, made by a CTest fixture (again only where
# their makers changed):
# tests/independent/capstone_rk4.py, written from the spec and not from marsatt, correct and with
# each known slip of the course's problem and with two and three at once, through the GMO interval
# (4100 s); one at dt = 0.25 s written after every step (samples between the control updates);
# and the correct one written in the file formats people use.
#   make_solutions.sh OUT_DIR PYTHON      exit 77 (CTest: skipped) when PYTHON has no NumPy
set -euo pipefail
out=$1
python=$2
indep=$(dirname "$0")/capstone_rk4.py
course=$(dirname "$0")/course_rk4.py
if ! "$python" -c "import numpy" 2> /dev/null; then
  echo "SKIP: the independent solutions need NumPy, and $python has none (apt-get install python3-numpy," \
       "or configure with -DPython3_EXECUTABLE=an interpreter that has it)"
  exit 77
fi
mkdir -p "$out"
# The solutions depend on this script, the independent RK4 and the interpreter (its NumPy and
# pandas) alone: made again only where one of those, or a file made, changed since they were made
# (their hashes in $out/.made), not at every suite run.
made() {
  { sha256sum "$0" "$indep" "$course" | cut -d' ' -f1
    "$python" -c "import sys, numpy; print(sys.version, numpy.__version__)"
    "$python" -c "import pandas; print(pandas.__version__)" 2> /dev/null || echo "no pandas"
    (cd "$out" && sha256sum ./*.csv ./course/*.csv 2> /dev/null); } | sha256sum | cut -d' ' -f1
}
if [ -s "$out/.made" ] && [ "$(cat "$out/.made")" = "$(made)" ]; then
  echo "the $(ls "$out"/*.csv "$out"/course/*.csv | wc -l) independent solutions in $out are as these scripts make them (rm $out/.made: made again)"
  exit 0
fi
rm -rf "$out"/*.csv "$out/course" "$out/.made"
tmp=$(mktemp -d "$out/.making.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
# Two workers (the CI machine's cores), each one Python process for its share (NumPy imported once,
# not once per solution: 0.1 s each), shared by the RK4 steps each solution takes (final / dt,
# four times that with control at every stage), the dearest first to the lighter worker.
split() {
  awk '{
      final = 6500; dt = 1; stages = 1
      for (k = 2; k <= NF; ++k) {
        if ($k == "--final") final = $(k + 1)
        if ($k == "--dt") dt = $(k + 1)
        if ($k == "--stagewise") stages = 4
      }
      printf "%.0f\t%s\n", final / dt * stages, $0
    }' | sort -rn | awk -v dir="$tmp" -F'\t' '{
      w = (load[0] <= load[1]) ? 0 : 1; load[w] += $1
      print $2 > (dir "/.worker" w)
    }'
}
split <<'LIST'
correct --final 4100
mu-rates --final 4100 --mu-rates
stagewise-control --final 4100 --stagewise
stagewise-mode-per-stage --final 4100 --stagewise --mode-per-stage
gmo-backward-fd --final 4100 --gmo-fd backward --h 0.1
gmo-forward-fd --final 4100 --gmo-fd forward --h 0.01
gmo-central-fd --final 4100 --gmo-fd central --h 0.1
central-roundoff --final 4100 --gmo-fd central --h 1e-4
gmo-dr-reversed --final 4100 --dr-reversed
no-mrp-switch --final 4100 --no-switch
rk4-step --final 4100 --dt 0.5
quarter --final 1000 --dt 0.25 --every-step
mu-rate-lmo --final 4100 --mu-rate-lmo
mu-rate-gmo --final 4100 --mu-rate-gmo
rate-frame --final 4100 --rate-frame
mrp-switch-in-stages --final 4100 --switch-in-stages
gains-rounded --final 4100 --gains-decimals 5
segment-handoff --final 4100 --segment-handoff
mrp-subtraction --final 4100 --mrp-subtraction
upper-reading --final 4100 --gmo-fd forward --h 0.01 --reading upper
shadow-after-crossing --final 4100 --record-before-switch
mrp-threshold --final 2000 --switch-threshold 5e-5
lmo-radius --final 4100 --lmo-radius 3796.2
gmo-radius --final 4100 --gmo-radius 20424.29
reference-offset --final 2500 --reference-offset 1
reference-behind --final 2500 --reference-offset -2
control-period --final 2500 --dt 0.1 --control-period 0.1
control-period-finer-step --final 1000 --dt 0.05 --control-period 0.1
control-period-and-step --final 1000 --dt 0.1 --control-period 0.2
inertial-reading --final 4100 --gmo-fd forward --h 1.0 --reading inertial
two-frame-fd --final 4100 --rate-frame --gmo-fd forward --h 1.0
two-step-fd --final 4100 --dt 0.5 --gmo-fd backward --h 0.1 --reading upper
three-frame-fd-mu --final 4100 --rate-frame --gmo-fd forward --h 1.0 --mu-rate-lmo
three-gains-handoff-subtraction --final 4100 --gains-decimals 5 --segment-handoff --mrp-subtraction
four-step-handoff-mu-fd --final 4100 --dt 0.1 --segment-handoff --handoff-lead 0.1 --mu-rates --gmo-fd forward --h 1e-3
LIST
pids=()
for w in 0 1; do
  [ -s "$tmp/.worker$w" ] && { "$python" "$indep" --many "$tmp" < "$tmp/.worker$w" & pids+=($!); }
done
status=0
for p in "${pids[@]}"; do wait "$p" || status=1; done
[ "$status" -eq 0 ] || { echo "make_solutions: an independent solution failed"; exit 1; }
rm -f "$tmp"/.worker*
# The review's course RK4 (tests/independent/course_rk4.py, no code shared with marsatt or the
# above) with slips no table lists and constants as written, for tests/defects_test.sh, in
# OUT_DIR/course/: over sun, nadir and the GMO interval's start (3300 s) unless said, two at a time.
mkdir "$tmp/course"
pids=()
while read -r name flags; do
  # shellcheck disable=SC2086
  "$python" "$course" "$tmp/course/$name.csv" $flags > /dev/null & pids+=($!)
  if ((${#pids[@]} >= 2)); then wait "${pids[0]}" || status=1; pids=("${pids[@]:1}"); fi
done <<'LIST'
triple --gmo-fd forward --h 1 --mu-rates both --gmo-r 20424.29
torque --torque-scale 1.000002,1.000002,1.000002 --fmt float32
th0 --final 4100 --mu-rates both --gmo-th0 250.00001 --fmt %.9f
ginc --final 4100 --gmo-inc 1e-9
cfd7 --final 4100 --gmo-fd central --h 1e-7
rate9 --final 4100 --gmo-rate 7.09e-5 --fmt %.9f
rate8 --final 4100 --gmo-rate 7.09e-5 --fmt %.8f
th0-8 --final 4100 --gmo-th0 249.99994 --fmt %.8f
gmo-r --final 3300 --gmo-r 20424.29
inertia --final 3300 --inertia 10,5,7.62
i33 --final 3300 --inertia 10,5,7.6
th0-i33 --final 3300 --inertia 10,5,7.6 --lmo-th0 60.1
gmo-raan --final 3300 --gmo-raan 5
gmo-inc --final 3300 --gmo-inc 0.1
p --final 3300 --P 0.1667
k-5g --final 3300 --K 0.00556 --fmt %.5g
kp --final 3300 --K 0.0056 --P 0.167
lmo-rate-f32 --final 3300 --lmo-rate 0.000884796 --fmt float32
k-run --final 3300 --K 0.00556
k-rounded-run --final 3300 --K 0.00556 --P 0.16667
lmo-rate --final 3300 --lmo-rate 0.000884796
correct-every-5 --final 3300 --every 5
gmo-r-every-5 --final 3300 --gmo-r 20424.29 --every 5
no-rates --final 3300 --no-rates
norate --final 3300 --gmo-rate-zero
pair --final 3300 --gmo-fd central --h 0.5 --reading vee --lmo-r 3796.2
LIST
for p in "${pids[@]}"; do wait "$p" || status=1; done
[ "$status" -eq 0 ] || { echo "make_solutions: a course_rk4.py solution failed"; exit 1; }
# the correct solution as the files people write: numpy.savetxt with a "# " header, its default
# (spaces, no header), tab-separated, MATLAB's writematrix (no header, 15 digits) and dlmwrite
# (5 digits), semicolons, Excel's "CSV UTF-8" (a byte-order mark, CRLF)
"$python" - "$tmp" <<'PY'
import sys
import numpy as np
out = sys.argv[1]
d = np.loadtxt(out + "/correct.csv", delimiter=",", skiprows=1)
hdr = "t,sigma_BN_1,sigma_BN_2,sigma_BN_3,omega_BN_B_1,omega_BN_B_2,omega_BN_B_3"
# (the rates first: a reader that ignores the header would take them for sigma)
names = hdr.split(",")
order = [0, 4, 5, 6, 1, 2, 3]
np.savetxt(out + "/format-savetxt-header.csv", d[:, order], delimiter=",", header=",".join(names[k] for k in order))
np.savetxt(out + "/format-savetxt-default.csv", d)
np.savetxt(out + "/format-tab.csv", d, delimiter="\t", header=hdr.replace(",", "\t"), comments="")
np.savetxt(out + "/format-writematrix.csv", d, delimiter=",", fmt="%.15g")
np.savetxt(out + "/format-dlmwrite.csv", d, delimiter=",", fmt="%.5g")
np.savetxt(out + "/format-semicolon.csv", d, delimiter=";", header=hdr.replace(",", ";"), comments="")
with open(out + "/format-excel.csv", "w", encoding="utf-8-sig", newline="\r\n") as f:
    f.write(hdr + "\n")
    for r in d:
        f.write(",".join(repr(float(x)) for x in r) + "\n")
# fixed decimals (fprintf('%.8f'), savetxt(fmt="%.8f")), 6 to 12, every column; sigma in full with
# the rates to 6 decimals; float32 (MATLAB single, NumPy float32, printed in full); a quaternion
# (beta_0 the scalar, first, from sigma by its definition) in float32 and to dlmwrite's 5 and 4
# significant digits, with its rates (review R5-02, R5-06, R5-08)
def write(name, header, rows, fmts):  # fmts: one per column, a printf format or "r" (repr: in full)
    with open(out + "/" + name, "w") as f:
        f.write(header + "\n")
        for r in rows:
            f.write(",".join(repr(float(x)) if c == "r" else c % x for c, x in zip(fmts, r)) + "\n")
for n in range(6, 13):
    write("format-fixed-%d.csv" % n, hdr, d, ["%%.%df" % n] * 7)
write("format-rates-6.csv", hdr, d, ["r"] * 4 + ["%.6f"] * 3)
write("format-float32.csv", hdr, np.hstack([d[:, :1], d[:, 1:].astype(np.float32)]), ["r"] * 7)
s = d[:, 1:4]
n2 = np.sum(s * s, axis=1, keepdims=True)
q = np.hstack([d[:, :1], (1 - n2) / (1 + n2), 2 * s / (1 + n2), d[:, 4:]])
qhdr = "t,beta_BN_0,beta_BN_1,beta_BN_2,beta_BN_3,omega_BN_B_1,omega_BN_B_2,omega_BN_B_3"
write("format-quat-float32.csv", qhdr, np.hstack([q[:, :1], q[:, 1:].astype(np.float32)]), ["r"] * 8)
for p in (5, 4):
    write("format-quat-%dg.csv" % p, qhdr, q, ["%%.%dg" % p] * 8)
try:  # pandas' to_csv, with its index as the first (unnamed) column and without
    import pandas as pd
    frame = pd.DataFrame(d, columns=hdr.split(","))
    frame.to_csv(out + "/format-pandas-index.csv")
    frame.to_csv(out + "/format-pandas.csv", index=False)
except ImportError:
    print("make_solutions: no pandas (apt-get install python3-pandas): its formats are not made")
PY
mv "$tmp"/*.csv "$out"/
mv "$tmp/course" "$out/course"
made > "$out/.made"
echo "made $(ls "$out"/*.csv "$out"/course/*.csv | wc -l) independent solutions in $out"
