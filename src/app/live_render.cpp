// The live mode's frame renderer. Until the off-screen renderer is linked in, frames carry no
// image (live.json and live.html are still written).
#include "app/live_session.hpp"

namespace chute {

FrameRenderer live_frame_renderer() { return {}; }

}  // namespace chute
