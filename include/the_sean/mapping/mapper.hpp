#pragma once
/// \file
/// The mapping half of ESVO / ESVO2 (without IMU) behind one interface (esvo.md sections 3, 5).
/// The pipeline calls Initialize() until it succeeds (SGM on the TS pair, masked by the newest
/// events), then Step() whenever the trigger policy says "map". A step block-matches selected
/// events along rectified epipolar lines, refines / evaluates their inverse depth, fuses the new
/// point set with a window of past sets into a depth frame rebuilt at the current pose, and may
/// publish it as the new tracking reference.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "the_sean/geometry/se3.hpp"
#include "the_sean/geometry/stereo_rig.hpp"
#include "the_sean/representation/adaptive_accumulation.hpp"
#include "the_sean/representation/time_surface.hpp"
#include "the_sean/mapping/mapping_options.hpp"
#include "the_sean/util/thread_pool.hpp"
#include "the_sean/util/timer.hpp"

namespace the_sean {

/// A published local map: the tracking reference.
struct ReferenceMap {
  int64_t t_ns = 0;                   ///< time of the TS observation it was built at
  SE3 T_world_ref = SE3::Identity();  ///< pose of rect_left at t_ns
  std::vector<Vec3> points_ref;       ///< points in the reference (rect_left at t_ns) frame [m]
  std::vector<float> inv_depth_variance;  ///< per point sigma^2 of the inverse depth [1/m^2]
  std::vector<int> age;                   ///< per point fusion count (ESVO age, +2 per fusion)
};

/// Everything a mapping call reads; pointers are owned by the caller and valid during the call.
struct MappingInput {
  int64_t t_ns = 0;                                   ///< observation time
  const TimeSurfaceFrame* ts = nullptr;               ///< TS pair at t_ns
  const AdaptiveAccumulationFrame* aa = nullptr;      ///< esvo2 only (else nullptr)
  /// Recent left events, rectified (xr/yr filled), sorted, covering at least the last 10 ms before
  /// t_ns. Events with t > t_ns may be present and must be ignored.
  const EventArray* left_events = nullptr;
  SE3 T_world_obs = SE3::Identity();                  ///< pose of rect_left at t_ns
  /// Pose of rect_left at an earlier time (tracked trajectory), for per-event virtual views;
  /// may be empty (then T_world_obs is used for every event).
  std::function<bool(int64_t, SE3*)> pose_at;
};

/// Counters and diagnostics of one call (also the SEAN reward inputs).
struct MappingResult {
  bool success = false;     ///< Initialize: SGM returned >= threshold points; Step: step ran
  bool published = false;   ///< a new ReferenceMap was published
  int n_sgm = 0;            ///< valid SGM depth points (Initialize)
  int n_events = 0;         ///< events / sampled points given to block matching
  int n_bm_matches = 0;     ///< block-matching successes
  int n_bm_valid = 0;       ///< matches surviving depth refinement and culling (the new point set)
  int n_fused = 0;          ///< compatible fusions while building the depth frame
  int map_size = 0;         ///< points in the depth frame after cleaning
};

class Mapper {
 public:
  virtual ~Mapper() = default;
  /// Creates the esvo or esvo2 mapper (options.method).
  static std::unique_ptr<Mapper> Create(const MappingOptions& options, const StereoRig& rig,
                                        const RectificationMaps& left, const RectificationMaps& right,
                                        ThreadPool* pool, StageTimer* timer);

  /// SGM initialisation; on success the SGM points form the first set and the map is published.
  virtual MappingResult Initialize(const MappingInput& in) = 0;
  /// One mapping step (requires a successful Initialize since the last Reset).
  virtual MappingResult Step(const MappingInput& in) = 0;
  /// Forgets all point sets (re-initialisation).
  virtual void Reset() = 0;
  /// Latest published map (nullptr before initialisation).
  virtual const ReferenceMap* reference() const = 0;
};

}  // namespace the_sean
