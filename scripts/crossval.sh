#!/usr/bin/env bash
# Honest quality figures: everything the detector learns (template bank + score calibration,
# jointDeep weights with their ETH negatives and hard negatives, the fused decision's weights) is
# fitted on some frames and reported on others, both ways:
#   fold A: fit on Bahnhof 1-3 and KITTI road 0-4, report Bahnhof 4-5 and KITTI 5-9;
#   fold B: fit on Bahnhof 4-5 and KITTI road 5-9, report Bahnhof 1-3 and KITTI 0-4.
# The KITTI road frames have no people: fitting uses their candidates as negatives, reporting
# counts the detections kept on them (false positives). The other people-free KITTI pairs
# (stereo 2012, 2015, the object demo: scripts/people_free_pairs.sh), which no fold reports,
# give both folds' verifiers more negatives. Each fold trains a verifier and reports it on its
# held-out candidates (the frame loop's candidates of the reported frames, labelled by the
# annotations: train-verifier --report-candidates); the whole script takes ~20 min. Usage: scripts/crossval.sh [OUT] (default
# runs/crossval); the summary is OUT/summary.md. Extra train-verifier options may be given in
# $TRAIN_VERIFIER_ARGS, another binary in $STEREOPED_BIN.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-runs/crossval}"
data="${STEREOPED_DATA_DIR:-$(pwd)/../shared/data}"
bin="${STEREOPED_BIN:-./build/release/bin/stereoped}"
eth="$data/eth_bahnhof"
seq="$eth/stereo_pairs"
calib="$eth/calibration/stereo_calibration_bahnhof.proto.txt"
annotations="$eth/annotations/bahnhof-annot.idl"
kitti="$data/kitti_odometry_slam_demo"
[ -x "$bin" ] || { echo "crossval: build first (bash scripts/build.sh release)" >&2; exit 1; }
[ -d "$seq" ] && [ -d "$kitti" ] || { echo "crossval: data missing under $data" >&2; exit 1; }
mkdir -p "$out"

# The people-free KITTI pairs in the layout `run` reads (the road pairs in two halves).
pairs="$out/pairs"
bash scripts/people_free_pairs.sh "$pairs"
kitti_config="$pairs/kitti_ground.yaml"
extra_people_free=(kitti2012_1226x370 kitti2012_1241x376 kitti2012_1242x375 kitti2015 kitti_object)

# fold NAME FIT_FIRST FIT_LAST REPORT_FIRST REPORT_LAST KITTI_FIT_HALF KITTI_REPORT_HALF
fold() {
  local name=$1 ff=$2 fl=$3 rf=$4 rl=$5 kf=$6 kr=$7
  local d="$out/fold_$name"
  mkdir -p "$d"
  echo "== fold $name: fit Bahnhof $ff-$fl + KITTI half $kf, report Bahnhof $rf-$rl + KITTI half $kr"
  "$bin" train-templates --sequence "$seq" --calib "$calib" --annotations "$annotations" \
      --first "$ff" --last "$fl" --kind weighted --out "$d/weighted.yaml" --log-level warn
  # Mining runs: the candidates depend on the depth stages, not on the verifier's weights.
  "$bin" run --sequence "$seq" --calib "$calib" --first "$ff" --last "$fl" \
      --templates "$d/weighted.yaml" --out "$d/mine_bahnhof" --log-level warn > /dev/null
  "$bin" run --sequence "$pairs/kitti_road_half$kf" --calib "$kitti/calib.txt" --config "$kitti_config" \
      --templates "$d/weighted.yaml" --out "$d/mine_kitti" --log-level warn > /dev/null
  local extra=()
  for s in "${extra_people_free[@]}"; do
    "$bin" run --sequence "$pairs/$s" --calib "$pairs/$s/calib.txt" --config "$kitti_config" \
        --templates "$d/weighted.yaml" --out "$d/mine_$s" --log-level warn > /dev/null
    extra+=(--people-free-negatives "$d/mine_$s")
  done
  # The reported frames' candidates, for the verifier's held-out figures only.
  "$bin" run --sequence "$seq" --calib "$calib" --first "$rf" --last "$rl" \
      --templates "$d/weighted.yaml" --out "$d/heldout_bahnhof" --log-level warn > /dev/null
  "$bin" run --sequence "$pairs/kitti_road_half$kr" --calib "$kitti/calib.txt" \
      --config "$kitti_config" --templates "$d/weighted.yaml" --out "$d/heldout_kitti" \
      --log-level warn > /dev/null
  "$bin" train-verifier --eth-frames "$ff-$fl" --data "$data" \
      --hard-negatives "$d/mine_bahnhof" --hard-negatives-annotations "$annotations" \
      --people-free-negatives "$d/mine_kitti" "${extra[@]}" \
      --report-candidates "$d/heldout_bahnhof" --report-annotations "$annotations" \
      --report-people-free "$d/heldout_kitti" --figures "$d/verifier_figures.md" \
      --out "$d/jointdeep.weights" --log-level warn ${TRAIN_VERIFIER_ARGS:-} \
      | sed -n '/^Held-out/,/^best epoch/p' | grep -v '^best epoch'
  # The decision's weights on the fitting frames, with this fold's bank and verifier.
  "$bin" run --sequence "$seq" --calib "$calib" --first "$ff" --last "$fl" \
      --templates "$d/weighted.yaml" --verifier-weights "$d/jointdeep.weights" \
      --out "$d/fit_bahnhof" --log-level warn > /dev/null
  "$bin" run --sequence "$pairs/kitti_road_half$kf" --calib "$kitti/calib.txt" --config "$kitti_config" \
      --templates "$d/weighted.yaml" --verifier-weights "$d/jointdeep.weights" \
      --out "$d/fit_kitti" --log-level warn > /dev/null
  "$bin" fit-decision --run "$d/fit_bahnhof" --annotations "$annotations" \
      --negative-run "$d/fit_kitti" --out "$d/decision.yaml" --log-level warn | grep fused_
  cat "$d/decision.yaml" "$kitti_config" > "$d/decision_kitti.yaml"
  # Reported frames: never seen by anything above.
  for verifier in jointdeep none; do
    "$bin" run --sequence "$seq" --calib "$calib" --first "$rf" --last "$rl" \
        --templates "$d/weighted.yaml" --verifier "$verifier" \
        --verifier-weights "$d/jointdeep.weights" --config "$d/decision.yaml" \
        --annotations "$annotations" --out "$d/report_bahnhof_$verifier" --save-detections \
        --log-level warn > /dev/null
  done
  "$bin" run --sequence "$pairs/kitti_road_half$kr" --calib "$kitti/calib.txt" \
      --config "$d/decision_kitti.yaml" --templates "$d/weighted.yaml" \
      --verifier-weights "$d/jointdeep.weights" --out "$d/report_kitti" --save-detections \
      --log-level warn > /dev/null
  # The jointdeep+hog variant: HOG's score of jointDeep's box as a third evidence, its rule
  # fitted the same way on the same frames.
  local jh=(--templates "$d/weighted.yaml" --verifier jointdeep+hog
            --verifier-weights "$d/jointdeep.weights" --log-level warn)
  "$bin" run --sequence "$seq" --calib "$calib" --first "$ff" --last "$fl" "${jh[@]}" \
      --out "$d/fit_bahnhof_hog" > /dev/null
  "$bin" run --sequence "$pairs/kitti_road_half$kf" --calib "$kitti/calib.txt" \
      --config "$kitti_config" "${jh[@]}" --out "$d/fit_kitti_hog" > /dev/null
  "$bin" fit-decision --run "$d/fit_bahnhof_hog" --annotations "$annotations" \
      --negative-run "$d/fit_kitti_hog" --out "$d/decision_hog.yaml" --log-level warn \
      | grep -E 'fused_|clamped' | sed 's/^/jointdeep+hog: /'
  cat "$d/decision_hog.yaml" "$kitti_config" > "$d/decision_hog_kitti.yaml"
  "$bin" run --sequence "$seq" --calib "$calib" --first "$rf" --last "$rl" "${jh[@]}" \
      --config "$d/decision_hog.yaml" --out "$d/report_bahnhof_jointdeep_hog" > /dev/null
  "$bin" run --sequence "$pairs/kitti_road_half$kr" --calib "$kitti/calib.txt" "${jh[@]}" \
      --config "$d/decision_hog_kitti.yaml" --out "$d/report_kitti_hog" > /dev/null
  for h in 50 100; do
    "$bin" eval --annotations "$annotations" --min-height "$h" \
        --detections "$d/report_bahnhof_jointdeep/detections.idl" --label "weighted+jointdeep" \
        --detections "$d/report_bahnhof_jointdeep_hog/detections.idl" \
        --label "weighted+jointdeep+hog" \
        --detections "$d/report_bahnhof_none/detections.idl" --label "weighted" \
        --out "$d/eval_$h" --log-level warn | sed -n '/^run /,$p' | grep -v '^outputs'
  done
  # Tracking: the default report's tracks (CLEAR-MOT, IDF1), and the detections when only
  # confirmed tracks are reported (docs/tracking.md).
  "$bin" run --sequence "$seq" --calib "$calib" --first "$rf" --last "$rl" \
      --templates "$d/weighted.yaml" --verifier-weights "$d/jointdeep.weights" \
      --config "$d/decision.yaml" --tracks-report confirmed --out "$d/report_bahnhof_confirmed" \
      --log-level warn > /dev/null
  "$bin" eval --annotations "$annotations" --tracks "$d/report_bahnhof_jointdeep" \
      --out "$d/eval_tracks" --log-level warn
  "$bin" eval --annotations "$annotations" \
      --detections "$d/report_bahnhof_confirmed/detections.idl" --label "confirmed tracks" \
      --out "$d/eval_confirmed" --no-plots --log-level warn | sed -n '/^run /,$p' | grep -v '^outputs'
  echo "misses (weighted+jointdeep, >= 50 px):"
  tail -n +2 "$d/report_bahnhof_jointdeep/misses.csv"
  local kept
  kept=$( (grep -o '(' "$d/report_kitti/detections.idl" || true) | wc -l)
  echo "KITTI half $kr (people-free, 5 frames): $kept kept detections (false positives)"
  kept=$( (grep -o '(' "$d/report_kitti_hog/detections.idl" || true) | wc -l)
  echo "KITTI half $kr, jointdeep+hog: $kept kept detections"
}

{
  fold A 1 3 4 5 0 1
  fold B 4 5 1 3 1 0
} 2>&1 | tee "$out/summary.md"
