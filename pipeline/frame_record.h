#pragma once
// One frame's line of detections.jsonl.

#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/frame_pipeline.h"
#include "io/frame_source.h"

namespace stereoped::pipeline {

nlohmann::json FrameRecord(const io::FrameInfo& frame, const FrameOutput& out);

}  // namespace stereoped::pipeline
