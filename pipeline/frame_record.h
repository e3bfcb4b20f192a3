#pragma once
// One frame's line of detections.jsonl.

#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/frame_pipeline.h"
#include "io/sequence.h"

namespace stereoped::pipeline {

nlohmann::json FrameRecord(const io::FramePaths& frame, const FrameOutput& out);

}  // namespace stereoped::pipeline
