#!/usr/bin/env bash
# The Python package against the CLI and SciPy, side by side on the paper case (2 s, 60 000 RK4
# steps), same machine, runs interleaved:
#
#   bash bench/peers/python.sh [REPEATS] [RK45_SPAN_S]
#
# - CLI: `rotorbear simulate --summary-only --out DIR` (release build), wall time of the whole
#   process and the run's own `wall_seconds` from summary.json;
# - Python: `rotorbear.simulate(case, analysis=False)` (keeps the 60 001 samples as NumPy
#   arrays), wall time of the call and the run's own `wall_seconds`;
# - SciPy solve_ivp RK45 of bench/peers/paper_model.py over RK45_SPAN_S (default 0.2 s),
#   scaled linearly to 2 s (as compare.sh does).
# Needs: cargo, and $PYTHON (default python3) with the rotorbear wheel, numpy and scipy installed
# (bash scripts/python-ci.sh builds the wheel; pip install -r bench/peers/requirements.txt).
set -euo pipefail
REPEATS=${1:-15}
SPAN=${2:-0.2}
# shellcheck source=bench/peers/setup.sh
. "$(dirname "$0")/setup.sh"
(cd "$ROOT" && cargo build --release -q -p rotorbear-cli)
"$PY" "$HERE/paper_model.py" rk45 --duration "$SPAN" --repeats 3 > "$tmp/rk45.json"
"$PY" - "$TARGET/release/rotorbear" "$REPEATS" "$tmp" "$SPAN" <<'PYEOF'
import json, statistics, subprocess, sys, time
import rotorbear as rb

cli, repeats, tmp, span = sys.argv[1], int(sys.argv[2]), sys.argv[3], float(sys.argv[4])
case = rb.Case.builtin("paper-6804")
rb.simulate(case, analysis=False, progress=False)  # warm-up (page faults, thread pool)
cli_outer, cli_inner, py_outer, py_inner = [], [], [], []
for i in range(repeats):
    t0 = time.perf_counter()
    subprocess.run([cli, "simulate", "--summary-only", "--quiet", "--out", f"{tmp}/cli"], check=True)
    cli_outer.append(time.perf_counter() - t0)
    with open(f"{tmp}/cli/summary.json") as f:
        summary = json.load(f)
    cli_inner.append(summary["wall_seconds"])
    t0 = time.perf_counter()
    run = rb.simulate(case, analysis=False, progress=False)
    py_outer.append(time.perf_counter() - t0)
    py_inner.append(run.summary["wall_seconds"])
    assert run.summary["final_state"] == summary["final_state"], "Python and CLI runs differ"
med = statistics.median
with open(f"{tmp}/rk45.json") as f:
    rk45 = json.load(f)["wall_s_median"] * 2.0 / span
print(f"paper case, 2 s simulated (60 000 RK4 steps), median of {repeats} interleaved runs")
print(f"{'':44}{'call / process (s)':>20}{'run itself (s)':>16}")
print(f"{'CLI simulate --summary-only':44}{med(cli_outer):>20.4f}{med(cli_inner):>16.4f}")
print(f"{'Python rotorbear.simulate(analysis=False)':44}{med(py_outer):>20.4f}{med(py_inner):>16.4f}")
print(f"Python / CLI: {med(py_outer) / med(cli_outer):.3f} (call vs process), "
      f"{med(py_inner) / med(cli_inner):.3f} (run vs run)")
print(f"SciPy solve_ivp RK45 rtol 1e-8, {span} s x {2.0 / span:g}: {rk45:.3f} s = "
      f"{rk45 / med(py_outer):.0f}x the Python call")
PYEOF
