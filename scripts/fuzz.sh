#!/usr/bin/env bash
# Fuzzes every parser for a bounded time with the libFuzzer targets of tests/fuzz/ (built by the
# asan preset, or by the fuzz preset with BUILD=build/fuzz). Usage:
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET=30] [TARGET ...]
# Each target starts from its committed seeds (tests/fuzz/corpus/<target>/), real files of the
# shared data (copied into build/.../fuzz-seeds/<target>/ at each run: calibrations, times,
# annotations, an image, the rosbag2 fixtures; none of it is committed) and what earlier runs here found
# (build/.../fuzz-corpus/<target>/, never committed). A crash, sanitizer report,
# leak, timeout (10 s per input) or > 2 GB of memory stops the script with the input saved in
# build/.../fuzz-artifacts/; fix the bug, then copy that input into tests/fuzz/corpus/<target>/
# (the normal suite replays the corpus) and add a named regression test.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
shift || true
build="${BUILD:-build/asan}"
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(eth_proto_rig eth_cal_rig opencv_yaml_rig idl config template_bank predecessor_template
           jointdeep_weights image kitti_calib_rig kitti_times pose_file manifest mcap
           ros2_messages ros1_messages ros1_bag rosbag2_sqlite rosbag2_metadata)
fi
data="${STEREOPED_DATA_DIR:-$(pwd)/../shared/data}"
# The shared data's files of each target's format (globs; those missing are left out).
real_seeds() {
  case $1 in
    eth_proto_rig) echo "$data"/eth_bahnhof/calibration/*.proto.txt ;;
    eth_cal_rig) echo "$data"/eth_bahnhof/calibration/*.cal ;;
    kitti_calib_rig) echo "$data"/kitti_odometry_slam_demo/calib.txt "$data"/kitti_object_stereo_rcnn_demo/demo/calib.txt ;;
    kitti_times) echo "$data"/kitti_odometry_slam_demo/times.txt ;;
    idl) echo "$data"/eth_bahnhof/annotations/*.idl ;;
    image) echo "$data"/eth_bahnhof/stereo_pairs/image_00000000_0.png ;;
    mcap) echo "$data"/ros2_rosbag2_fixtures/mcap/*/*.mcap ;;
    rosbag2_sqlite) echo "$data"/ros2_rosbag2_fixtures/sqlite3/*/*.db3 ;;
    rosbag2_metadata) echo "$data"/ros2_rosbag2_fixtures/*/*/metadata.yaml ;;
  esac
}
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
# No exemptions: every parser is read with yaml-cpp or our own code, and a timeout fails like
# a crash. (OpenCV 4.6's cv::FileStorage looped forever on corrupt base64 blocks, see
# tests/fuzz/corpus/template_bank/timeout-*; nothing reads untrusted input with it any more.)
mkdir -p "$build/fuzz-artifacts"
status=0
for t in "${targets[@]}"; do
  exe="$build/tests/fuzz/fuzz_$t"
  [ -x "$exe" ] || { echo "fuzz: $exe is not built (cmake --build --preset asan)"; exit 1; }
  work="$build/fuzz-corpus/$t"
  seeds="$build/fuzz-seeds/$t"
  mkdir -p "$work" "$seeds"
  for f in $(real_seeds "$t"); do if [ -f "$f" ]; then cp "$f" "$seeds/$(echo "${f#"$data"/}" | tr / _)"; fi; done
  log="$build/fuzz-artifacts/$t.log"
  code=0
  "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$build/fuzz-artifacts/$t-" "$work" "tests/fuzz/corpus/$t" "$seeds" \
      >"$log" 2>&1 || code=$?
  if [ $code -eq 0 ]; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1 || true)
    [ -n "$runs" ] || runs=$(grep -o '^#[0-9]*: cov' "$log" | tail -1 | tr -dc '0-9' || true)
    echo "fuzz $t: ${seconds}s, ${runs:-?} inputs, $(find "$work" -type f | wc -l) in the corpus, no crash"
  else
    echo "fuzz $t: FAILED (log $log)"
    grep -E 'ERROR|SUMMARY|Test unit written|==[0-9]+==' "$log" | head -20 || true
    status=1
  fi
done
exit $status
