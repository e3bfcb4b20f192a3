#!/usr/bin/env bash
# A long run: the ETH Bahnhof frames looped N times (default 1000) through `stereoped run
# --repeat`, its resident memory sampled from outside every 0.5 s. Prints the memory growth after
# warm-up and the per-frame time of the first and last 100 frames (mean, p95). Not a test (it
# takes minutes); numbers go to the issue notes. Usage:
#   bash scripts/long_run.sh [REPEAT=1000] [OUT=runs/long_run]
# Needs a Release build (bash scripts/build.sh release); extra arguments after OUT go to `run`.
set -euo pipefail
cd "$(dirname "$0")/.."
repeat="${1:-1000}"
out="${2:-runs/long_run}"
shift 2 || shift $# || true
data="${STEREOPED_DATA_DIR:-../shared/data}"
exe=build/release/bin/stereoped
[ -x "$exe" ] || { echo "long_run: $exe is not built (bash scripts/build.sh release)"; exit 1; }
mkdir -p "$out"
rss_log="$out/rss.csv"
echo "elapsed_s,vmrss_kb" > "$rss_log"

start=$(date +%s.%N)
"$exe" run --sequence "$data/eth_bahnhof/stereo_pairs" \
    --calib "$data/eth_bahnhof/calibration/stereo_calibration_bahnhof.proto.txt" \
    --out "$out" --repeat "$repeat" --log-level warn "$@" > "$out/stdout.txt" &
pid=$!
while kill -0 "$pid" 2>/dev/null; do
  rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
  [ -n "$rss" ] && echo "$(echo "$(date +%s.%N) - $start" | bc),$rss" >> "$rss_log"
  sleep 0.5
done
code=0
wait "$pid" || code=$?
tail -n 3 "$out/stdout.txt"

python3 - "$out" <<'PY'
import csv, statistics, sys
out = sys.argv[1]
rss = [(float(r["elapsed_s"]), int(r["vmrss_kb"])) for r in csv.DictReader(open(out + "/rss.csv"))]
rows = list(csv.DictReader(open(out + "/timing.csv")))
total_col = "total" if "total" in rows[0] else list(rows[0])[-1]
ms = [float(r[total_col]) for r in rows]
def p95(v):
    s = sorted(v)
    return s[min(len(s) - 1, int(round(0.95 * (len(s) - 1))))]
n = len(ms)
wall = rss[-1][0] if rss else 0.0
# Warm-up: the first 10 % of the run's wall time (first-touch memory, OpenCV pools, caches).
warm = [kb for t, kb in rss if t >= 0.1 * wall]
base = warm[0] if warm else rss[0][1]
peak = max(kb for _, kb in rss)
end = rss[-1][1]
print(f"frames {n}, wall {wall:.0f} s, {len(rss)} RSS samples")
print(f"VmRSS after warm-up {base / 1024:.1f} MB, at the end {end / 1024:.1f} MB, peak "
      f"{peak / 1024:.1f} MB: growth {100.0 * (end - base) / base:+.2f} % (peak {100.0 * (peak - base) / base:+.2f} %)")
first, last = ms[:100], ms[-100:]
print(f"frame time ({total_col}) first 100: mean {statistics.mean(first):.2f} ms, p95 {p95(first):.2f} ms; "
      f"last 100: mean {statistics.mean(last):.2f} ms, p95 {p95(last):.2f} ms; "
      f"all: mean {statistics.mean(ms):.2f} ms, p95 {p95(ms):.2f} ms")
PY
exit $code
