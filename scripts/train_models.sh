#!/usr/bin/env bash
# Retrains everything the default `run` uses, from the shared data, with the exact commands
# behind the committed files:
#   data/templates/{single,weighted,orientation,distance}.yaml  (Bahnhof 1-5)
#   data/verifier/jointdeep.weights  (MIT / ETH 1-5 / INRIA, plus the frame loop's own candidates
#                                     on Bahnhof 1-5 away from people and on the KITTI road pairs)
#   data/config/decision_fit.yaml    (the fused rule's weights; copied into DecisionOptions)
# ~8 minutes on one core. The quality figures of the README come from scripts/crossval.sh,
# which fits the same way on part of the frames and reports the others.
set -euo pipefail
cd "$(dirname "$0")/.."
data="${STEREOPED_DATA_DIR:-$(pwd)/../shared/data}"
bin="${STEREOPED_BIN:-./build/release/bin/stereoped}"
eth="$data/eth_bahnhof"
kitti="$data/kitti_odometry_slam_demo"
work="${1:-runs/train_models}"
mkdir -p "$work/kitti" data/templates data/verifier data/config
for i in $(seq 0 9); do
  ln -sf "$(realpath "$kitti/image_2/$(printf %06d "$i").png")" "$work/kitti/$(printf image_%08d_0.png "$i")"
  ln -sf "$(realpath "$kitti/image_3/$(printf %06d "$i").png")" "$work/kitti/$(printf image_%08d_1.png "$i")"
done
printf 'ground:\n  camera_height_m: 1.65\n' > "$work/kitti.yaml"
common=(--calib "$eth/calibration/stereo_calibration_bahnhof.proto.txt")
for kind in single weighted orientation distance; do
  "$bin" train-templates --sequence "$eth/stereo_pairs" "${common[@]}" \
      --annotations "$eth/annotations/bahnhof-annot.idl" --first 1 --last 5 \
      --kind "$kind" --out "data/templates/$kind.yaml" --log-level warn
done
# The frame loop's candidates (they depend on the depth stages, not on the verifier).
"$bin" run --sequence "$eth/stereo_pairs" "${common[@]}" --first 1 --last 5 \
    --out "$work/mine_bahnhof" --log-level warn > /dev/null
"$bin" run --sequence "$work/kitti" --calib "$kitti/calib.txt" --config "$work/kitti.yaml" \
    --out "$work/mine_kitti" --log-level warn > /dev/null
"$bin" train-verifier --data "$data" --out data/verifier/jointdeep.weights \
    --hard-negatives "$work/mine_bahnhof" --hard-negatives-annotations "$eth/annotations/bahnhof-annot.idl" \
    --people-free-negatives "$work/mine_kitti" --log-level warn
# The fused rule on the same frames, with the new verifier.
"$bin" run --sequence "$eth/stereo_pairs" "${common[@]}" --first 1 --last 5 \
    --out "$work/fit_bahnhof" --log-level warn > /dev/null
"$bin" run --sequence "$work/kitti" --calib "$kitti/calib.txt" --config "$work/kitti.yaml" \
    --out "$work/fit_kitti" --log-level warn > /dev/null
"$bin" fit-decision --run "$work/fit_bahnhof" --annotations "$eth/annotations/bahnhof-annot.idl" \
    --negative-run "$work/fit_kitti" --out data/config/decision_fit.yaml --log-level warn
