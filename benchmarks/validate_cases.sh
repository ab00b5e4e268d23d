# The trajectories the validate benchmarks time (sourced by validate_speed.sh and web_speed.sh):
# the 6500 s mission solved by the independent solution (tests/independent/capstone_rk4.py),
# consistent and with one, two and three slips at once.
#   make_validate_cases DIR   writes DIR/0.csv ... (cases[k] is "label|the solution's flags") with
#                             Debian's python3, which has NumPy ($python, for the caller too)
make_validate_cases() {
  python=/usr/bin/python3
  "$python" -c "import numpy" 2> /dev/null || { echo "$(basename "$0"): $python has no NumPy" >&2; exit 2; }
  cases=("consistent|"
         "one slip: gmo-backward-fd (h = 0.1 s)|--gmo-fd backward --h 0.1"
         "two: rate-frame + gmo-forward-fd (h = 1 s)|--rate-frame --gmo-fd forward --h 1.0"
         "two: gmo-backward-fd (h = 0.1 s, upper) + rk4-step (dt = 0.5 s)|--dt 0.5 --gmo-fd backward --h 0.1 --reading upper"
         "three: rate-frame + gmo-forward-fd (h = 1 s) + mu-rate-lmo|--rate-frame --gmo-fd forward --h 1.0 --mu-rate-lmo"
         "three: gains-rounded (5) + segment-handoff + mrp-subtraction|--gains-decimals 5 --segment-handoff --mrp-subtraction")
  echo "$(basename "$0"): making ${#cases[@]} independent 6500 s solutions" >&2
  pids=()
  for k in "${!cases[@]}"; do
    # shellcheck disable=SC2086
    "$python" tests/independent/capstone_rk4.py "$1/$k.csv" ${cases[$k]#*|} & pids+=($!)
  done
  for p in "${pids[@]}"; do wait "$p"; done
}
