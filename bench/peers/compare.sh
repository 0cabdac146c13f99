#!/usr/bin/env bash
# Side-by-side timing of rotorbear against the SciPy/NumPy peers of paper_model.py on the
# paper case (1.46 kg, 2500 rpm), same machine, same model. Prints medians and ratios, and
# checks that the peers' final states agree with rotorbear's.
#
#   bash bench/peers/compare.sh [REPEATS] [RK45_SPAN_S]
#
# - rotorbear RK4, 2 s (60 000 steps), summary only: median of 3*REPEATS runs;
# - NumPy RK4 (vectorised over the balls), dt = 1/30000, full 2 s: median of REPEATS runs;
#   its final state after RK45_SPAN_S must match rotorbear RK4's to 1e-8 relative (same method,
#   same steps). Not at 2 s: the undamped paper case amplifies round-off by ~e every 0.03 s
#   (1e-13 at 0.05 s, 3e-10 at 0.2 s, 2e-6 at 0.5 s, O(1) at 2 s), so only a short run can show
#   that two implementations integrate the same equations;
# - SciPy solve_ivp RK45 vs rotorbear DOPRI5, rtol 1e-8, atol 1e-14 m, max_step 1e-4 s: both on
#   RK45_SPAN_S (default 0.2 s) and scaled linearly to 2 s (pure-Python RK45 takes ~25 s for the
#   full 2 s); final states must agree to 1e-3 relative (different step controllers around the
#   contact law's jumps pick different steps; see docs/performance.md).
# Needs: cargo, python3 with numpy and scipy (pip install -r bench/peers/requirements.txt).
set -euo pipefail
REPEATS=${1:-3}
SPAN=${2:-0.2}
# shellcheck source=bench/peers/setup.sh
. "$(dirname "$0")/setup.sh"
(cd "$ROOT" && cargo build --release -q -p rotorbear --example long_run)
RB="$TARGET/release/examples/long_run"

echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; $($PY -c 'import numpy,scipy,sys;print(f"python {sys.version.split()[0]}, numpy {numpy.__version__}, scipy {scipy.__version__}")')"
"$RB" 2 rk4 $((3 * REPEATS)) > "$tmp/rb_rk4.jsonl"
"$RB" "$SPAN" dopri5 $((3 * REPEATS)) > "$tmp/rb_dp_span.jsonl"
"$RB" 2 dopri5 "$REPEATS" > "$tmp/rb_dp_full.jsonl"
"$RB" "$SPAN" rk4 1 > "$tmp/rb_rk4_span.jsonl"
"$PY" "$HERE/paper_model.py" rk4 --duration "$SPAN" --repeats 1 > "$tmp/np_rk4_span.json"
"$PY" "$HERE/paper_model.py" rk4 --duration 2 --repeats "$REPEATS" > "$tmp/np_rk4.json"
"$PY" "$HERE/paper_model.py" rk45 --duration "$SPAN" --repeats "$REPEATS" > "$tmp/sp_rk45.json"

"$PY" - "$tmp" "$SPAN" <<'PYEOF'
import json, statistics, sys
tmp, span = sys.argv[1], float(sys.argv[2])
def jl(name):
    return [json.loads(l) for l in open(f"{tmp}/{name}")]
def med(rs):
    return statistics.median(r["wall_s"] for r in rs)
def rel(a, b):
    return max(abs(x - y) / max(abs(x), abs(y), 1e-300) for x, y in zip(a, b))
rb_rk4, rb_dp_span, rb_dp_full = jl("rb_rk4.jsonl"), jl("rb_dp_span.jsonl"), jl("rb_dp_full.jsonl")
np_rk4, sp = json.load(open(f"{tmp}/np_rk4.json")), json.load(open(f"{tmp}/sp_rk45.json"))
scale = 2.0 / span
t_rb, t_np = med(rb_rk4), np_rk4["wall_s_median"]
t_rbd_span, t_sp_span = med(rb_dp_span), sp["wall_s_median"]
e_rk4 = rel(jl("rb_rk4_span.jsonl")[-1]["final_state"],
            json.load(open(f"{tmp}/np_rk4_span.json"))["final_state"])
e_dp = rel(rb_dp_span[-1]["final_state"], sp["final_state"])
print(f"{'run (2 s simulated, paper case)':<46}{'median wall (s)':>16}{'ratio':>10}")
print(f"{'rotorbear RK4, dt = 1/30000 (60 000 steps)':<46}{t_rb:>16.4f}{1.0:>10.0f}")
print(f"{'NumPy RK4 (vectorised over balls), same dt':<46}{t_np:>16.3f}{t_np / t_rb:>10.0f}")
print(f"{'rotorbear DOPRI5 rtol 1e-8 (full 2 s)':<46}{med(rb_dp_full):>16.4f}{'':>10}")
print(f"{f'rotorbear DOPRI5, {span} s x {scale:g}':<46}{t_rbd_span * scale:>16.4f}{1.0:>10.0f}")
print(f"{f'SciPy solve_ivp RK45 rtol 1e-8, {span} s x {scale:g}':<46}{t_sp_span * scale:>16.3f}{t_sp_span / t_rbd_span:>10.0f}")
print(f"SciPy RK45 / rotorbear RK4 (each at its own method): {t_sp_span * scale / t_rb:.0f}x")
print(f"agreement: NumPy RK4 vs rotorbear RK4 at {span} s: max rel {e_rk4:.1e} (limit 1e-8)")
print(f"agreement: SciPy RK45 vs rotorbear DOPRI5 at {span} s: max rel {e_dp:.1e} (limit 1e-3); "
      f"rhs evaluations {sp['rhs_evaluations']} vs {rb_dp_span[-1]['rhs_evaluations']}")
ok = e_rk4 < 1e-8 and e_dp < 1e-3
print("agreement:", "OK" if ok else "FAILED")
sys.exit(0 if ok else 1)
PYEOF
