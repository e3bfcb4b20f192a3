#pragma once
// One frame's line of detections.jsonl.

#include <string>

#include <nlohmann/json.hpp>

#include "app/frame_pipeline.h"
#include "app/sequence.h"

namespace stereoped::app {

nlohmann::json FrameRecord(const FramePaths& frame, const FrameOutput& out);

}  // namespace stereoped::app
