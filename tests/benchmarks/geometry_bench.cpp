// Rectification maps and undistortion on the real calibrations (../shared/data/calib).

#include <benchmark/benchmark.h>

#include <string>

#include "the_sean/geometry/calibration_io.hpp"

namespace the_sean {
namespace {

const std::string kData = TSB_SHARED_DATA_DIR;

StereoRig RigByIndex(int64_t i) {
  switch (i) {
    case 0:
      return LoadEsvoCalibration(kData + "/calib/rpg/left.yaml", kData + "/calib/rpg/right.yaml");
    case 1:
      return LoadEsvoCalibration(kData + "/calib/mvsec/left.yaml", kData + "/calib/mvsec/right.yaml");
    default:
      return LoadDsecCamToCam(kData + "/calib/dsec/zurich_city_04_a/cam_to_cam.yaml");
  }
}

const char* kNames[] = {"rpg", "mvsec", "dsec"};

// Both maps of the left camera (raw->rect LUT, rect->raw remap tables, validity mask).
void BM_BuildLeftMaps(benchmark::State& state) {
  const StereoRig rig = RigByIndex(state.range(0));
  state.SetLabel(kNames[state.range(0)]);
  for (auto _ : state) {
    RectificationMaps m = BuildLeftMaps(rig);
    benchmark::DoNotOptimize(m.raw_to_rect_x.data());
  }
  state.SetItemsProcessed(state.iterations() * rig.left.width * rig.left.height);
}
BENCHMARK(BM_BuildLeftMaps)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// Only the raw->rect part (OpenCV undistortPoints + reprojection check) on the full raw grid.
void BM_RawToRectGrid(benchmark::State& state) {
  const StereoRig rig = RigByIndex(state.range(0));
  state.SetLabel(kNames[state.range(0)]);
  for (auto _ : state) {
    cv::Mat g = RawToRectGrid(rig.left, rig.R_rect_left, rig.P_left);
    benchmark::DoNotOptimize(g.data);
  }
  state.SetItemsProcessed(state.iterations() * rig.left.width * rig.left.height);
}
BENCHMARK(BM_RawToRectGrid)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// Newton undistortion of every raw pixel (the simulator's ray table).
void BM_UndistortAllPixels(benchmark::State& state) {
  const StereoRig rig = RigByIndex(state.range(0));
  state.SetLabel(kNames[state.range(0)]);
  const CameraIntrinsics& c = rig.left;
  for (auto _ : state) {
    double acc = 0;
    for (int y = 0; y < c.height; ++y) {
      for (int x = 0; x < c.width; ++x) acc += c.UndistortToNormalized(Vec2(x, y)).x();
    }
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(state.iterations() * c.width * c.height);
}
BENCHMARK(BM_UndistortAllPixels)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace the_sean
