// Ray table of a calibrated camera (separate object file: the only simulator code that needs the
// camera model's undistortion).

#include "the_sean/events/sim/renderer.hpp"
#include "the_sean/util/error.hpp"

namespace the_sean {

RayTable RayTable::FromCamera(const CameraIntrinsics& cam) {
  TSB_ENSURE(cam.width > 0 && cam.height > 0, DataError, "camera has no sensor size ({} x {})", cam.width, cam.height);
  return FromFunction(cam.width, cam.height,
                      [&](int x, int y) { return cam.UndistortToNormalized(Vec2(static_cast<double>(x), static_cast<double>(y))); });
}

}  // namespace the_sean
