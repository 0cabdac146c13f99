#!/usr/bin/env bash
# The paper case's benchmark under the `release` profile (what the README's main command
# builds: thin LTO, 16 codegen units) and the `bench` profile (fat LTO, one codegen unit), side
# by side in one run: each criterion binary is built once, then they run in turn ROUNDS times
# (default 3) so that a burst of load from elsewhere falls on both. Prints each round's
# estimates and the lowest per profile.
#
#   bash bench/profiles.sh [ROUNDS] [FILTER]     (FILTER default: simulate/paper-rk4-60000)
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
filter=${2:-simulate/paper-rk4-60000}
bin_of() {
    cargo bench -p rotorbear --bench core --profile "$1" --no-run --message-format=json 2>/dev/null |
        python3 -c 'import json,sys
for l in sys.stdin:
    m = json.loads(l)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == "core" and m.get("executable"):
        print(m["executable"])'
}
declare -A bins
for p in release bench; do
    echo "== building the benchmarks with profile $p"
    cargo bench -p rotorbear --bench core --profile "$p" --no-run
    bins[$p]=$(bin_of "$p")
done
declare -A best
for r in $(seq 1 "$rounds"); do
    for p in release bench; do
        line=$("${bins[$p]}" --bench "$filter" --noplot 2>/dev/null | grep -E "time:" | head -1)
        # criterion prints "time:   [low est high]"; take the estimate
        est=$(echo "$line" | sed -E 's/.*\[([^ ]+ [^ ]+) ([^ ]+) ([^ ]+) .*/\2 \3/')
        echo "round $r $p: $est"
        val=$(echo "$est" | awk '{v=$1; u=$2; if(u=="µs"||u=="us")v/=1000; if(u=="ns")v/=1e6; if(u=="s")v*=1000; print v}')
        if [[ -z "${best[$p]:-}" ]] || awk "BEGIN{exit !($val < ${best[$p]})}"; then best[$p]=$val; fi
    done
done
echo "lowest estimate: release ${best[release]} ms, bench ${best[bench]} ms"
awk "BEGIN{printf \"release / bench = %.3f\n\", ${best[release]} / ${best[bench]}}"
