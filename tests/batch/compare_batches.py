#!/usr/bin/env python3
"""compare_batches.py A_ROOT B_ROOT LABEL...: the same rows run twice (in turn, and under a
scheduler) gave the same outputs: detections.idl byte for byte, detections.jsonl line by line
without the wall-clock timestamps, and the pooled report.json byte for byte."""
import json
import pathlib
import sys

a, b = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
bad = []


def frames(path):
    out = []
    for line in path.read_text().splitlines():
        record = json.loads(line)
        record.pop("timestamp_s", None)
        out.append(record)
    return out


for label in sys.argv[3:]:
    for name in ("detections.idl",):
        if (a / label / name).read_bytes() != (b / label / name).read_bytes():
            bad.append(f"{label}/{name} differs")
    fa, fb = frames(a / label / "detections.jsonl"), frames(b / label / "detections.jsonl")
    if not fa:
        bad.append(f"{label}: no frame")
    if fa != fb:
        bad.append(f"{label}/detections.jsonl differs ({len(fa)} and {len(fb)} frames)")
if (a / "report" / "report.json").read_bytes() != (b / "report" / "report.json").read_bytes():
    bad.append("report/report.json differs")
for line in bad:
    print("compare_batches:", line)
sys.exit(1 if bad else 0)
