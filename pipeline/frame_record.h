#pragma once
// One frame's line of detections.jsonl.

#include <nlohmann/json.hpp>
#include <string>

#include "io/frame_source.h"
#include "pipeline/frame_pipeline.h"

namespace stereoped::pipeline {

nlohmann::json FrameRecord(const io::FrameInfo& frame, const FrameOutput& out);

}  // namespace stereoped::pipeline
