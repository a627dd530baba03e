#pragma once
/// \file
/// Subcommands of the_sean_bench. Each Add*Command registers its options on `app` and returns
/// the function to run when that subcommand was chosen; the function returns the exit code and
/// may throw the library's typed exceptions (mapped to exit codes in main).

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "the_sean/events/sim/twin.hpp"
#include "the_sean/geometry/stereo_rig.hpp"
#include "the_sean/geometry/trajectory.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/parse.hpp"

namespace the_sean::apps {

using CommandFn = std::function<int()>;

/// The twin folder of a sequence path: the folder itself, or the folder holding the file.
inline std::string TwinDirOf(const std::string& seq) {
  if (DirExists(seq)) return seq;
  const std::size_t slash = seq.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : seq.substr(0, slash);
}

/// Ground-truth poses of the rectified left camera, T_gtworld_rectleft(t) (the pipeline's
/// convention), as a pose function that returns false where there is no ground truth.
using GtPoseFn = std::function<bool(int64_t, SE3*)>;
/// From a twin's exact motion (its simulated span).
inline GtPoseFn TwinRectLeftPoses(std::shared_ptr<const TwinGroundTruth> twin) {
  return [twin](int64_t t, SE3* T) {
    if (t < twin->t_begin_ns() || t > twin->t_end_ns()) return false;
    *T = twin->PoseRectLeft(t);
    return true;
  };
}
/// Interpolated from a trajectory of the raw left camera, T_world_left (TUM ground truth).
inline GtPoseFn TrajectoryRectLeftPoses(const Trajectory& T_world_left, const StereoRig& rig) {
  auto rect = std::make_shared<const Trajectory>(T_world_left.RightMultiplied(rig.T_left_rectleft()));
  return [rect](int64_t t, SE3* T) { return rect->Interpolate(t, T); };
}

/// CLI11 check of a --seed value: a decimal integer in [0, max]. (CLI11's own conversion to an
/// unsigned type accepts "-3" as 2^64 - 3 and saturates larger numbers: a seed the user did not mean.)
inline CLI::Validator SeedValidator(uint64_t max = UINT64_MAX) {
  return CLI::Validator(
      [max](std::string& text) -> std::string {
        uint64_t v = 0;
        const char* end = text.data() + text.size();
        if (text.empty() || ParseInt(text.data(), end, &v) != end || v > max) {
          return "must be an integer in [0, " + std::to_string(max) + "], got '" + text + "'";
        }
        return std::string();
      },
      "0.." + std::to_string(max), "seed");
}

/// CLI11 check of a number option: finite (CLI11 converts "nan" and "inf" to doubles, and the
/// commands use NaN for "not given", so `--duration nan` would silently mean no limit).
inline CLI::Validator FiniteNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0.0;
        if (!ParseDouble(text, &v) || !std::isfinite(v)) {
          return "must be a finite number, got '" + text + "'";
        }
        return std::string();
      },
      "", "finite");
}

/// Warns on stderr (one line per camera) when the rectification maps put fewer than half of a
/// sensor's pixels inside the rectified image: the calibration (distortion, rectification, the
/// wrong file) is then almost certainly off, and a run would track nothing without saying why.
inline void WarnOnPoorRectification(const RectificationMaps& left, const RectificationMaps& right,
                                    const std::string& calib_source) {
  for (const auto& [maps, which] : {std::pair<const RectificationMaps*, const char*>{&left, "left"},
                                    std::pair<const RectificationMaps*, const char*>{&right, "right"}}) {
    const double f = maps->InsideFraction();
    if (f < 0.5) {
      std::fprintf(stderr,
                   "the_sean_bench: warning: the calibration (%s) maps only %.1f %% of the %s sensor's pixels "
                   "into the rectified image; check its distortion and rectification\n",
                   calib_source.c_str(), 100.0 * f, which);
    }
  }
}

CommandFn AddEvalCommand(CLI::App& app);
CommandFn AddInfoCommand(CLI::App& app);
CommandFn AddSimulateCommand(CLI::App& app);
CommandFn AddRunCommand(CLI::App& app);
CommandFn AddMapCommand(CLI::App& app);

}  // namespace the_sean::apps
