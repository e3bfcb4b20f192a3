#!/usr/bin/env bash
# Retrains the committed template banks in data/templates/ from the ETH Bahnhof frames 1-5
# with this project's own front-end (the exact commands behind the committed files).
set -euo pipefail
cd "$(dirname "$0")/.."
data="${STEREOPED_DATA_DIR:-$(pwd)/../shared/data}/eth_bahnhof"
bin=./build/release/app/stereoped
mkdir -p data/templates
for kind in single weighted orientation distance; do
  "$bin" train-templates --sequence "$data/stereo_pairs" \
      --calib "$data/calibration/stereo_calibration_bahnhof.proto.txt" \
      --annotations "$data/annotations/bahnhof-annot.idl" --first 1 --last 5 \
      --kind "$kind" --out "data/templates/$kind.yaml"
done
