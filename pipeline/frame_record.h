#pragma once
// One frame's line of detections.jsonl.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/stereo_frame.h"
#include "pipeline/frame_pipeline.h"

namespace stereoped::pipeline {

nlohmann::json FrameRecord(const common::FrameInfo& frame, const FrameOutput& out);

// tracks.csv: a row per live track per frame. Columns: frame (its name), index, timestamp_s,
// track_id, state (tentative | confirmed | coasting), reference (ground | world: the frame x, z
// and the velocity are in), x_m, z_m, vx_mps, vz_mps, ground_x_m, ground_z_m (this frame's
// ground coordinates), x1, y1, x2, y2 (the raw left-image box: the detection's, or predicted
// when coasting; empty when it cannot be drawn), detected (1: a detection this frame).
std::string TracksCsvHeader();
std::vector<std::string> TracksCsvRows(const common::FrameInfo& frame, const FrameOutput& out);

}  // namespace stereoped::pipeline
