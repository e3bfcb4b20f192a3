#pragma once
// A frame source that reads ahead on its own thread: while the caller processes frame t, the
// worker reads and decodes frames t+1.. (up to `depth` pairs held). The caller sees the inner
// source's frames, skips, end and errors in the same order as without it. `run --threads 2`
// uses it to take PNG decoding (~8 ms per 640x480 image here) off the critical path.

#include <memory>

#include "common/stereo_frame.h"

namespace stereoped::pipeline {

// Takes over `inner`. Describe(), size() and CalibrationHint() are the inner source's, read
// once here (the worker owns the inner source from now on). An exception thrown by the inner
// Next() is rethrown by the Next() that would have returned that frame; the worker stops there.
// `depth` >= 1 pairs are held at most (a pair of 640x480 BGR images is 1.8 MB).
std::unique_ptr<common::FrameSource> Prefetch(std::unique_ptr<common::FrameSource> inner,
                                              int depth = 2);

}  // namespace stereoped::pipeline
