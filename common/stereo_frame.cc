#include "common/stereo_frame.h"

namespace stereoped::common {

FrameSource::~FrameSource() = default;

}  // namespace stereoped::common
