#pragma once
/// \file
/// Scenes of the digital twins: textured rectangles (planes with an extent) placed in the world of
/// the real ground truth, and the builders of the dataset-specific scenes.
///
/// Builders place geometry around the actual camera path so that the cameras always look at
/// textured structure inside the dataset's depth range:
///  - RPG (tabletop, monitor, bin, desk): a room whose floor is a support plane hit by the mean
///    viewing ray at `support_distance_m`; objects stand around the point `target_distance_m` along
///    the mean viewing direction; back wall, side walls and ceiling close the view (0.5-3 m).
///  - MVSEC indoor_flying: a room enclosing the flight with `room_margin_m` clearance, boxes,
///    pillars and panels on the floor and walls (1-6 m).
///  - DSEC zurich_city_04: a street canyon following the driven path, cut into straight segments:
///    road plane `camera_height_m` below the camera, facades both sides with random setbacks and
///    heights (gaps for side streets), parked cars and poles along the kerbs; the sky is untextured.
/// Every object keeps `near_m` from every camera position of the path (checked, dropped or pushed
/// away otherwise), so no surface comes closer than the texture anti-aliasing design distance.

#include <cstdint>
#include <string>
#include <vector>

#include "the_sean/geometry/se3.hpp"
#include "the_sean/util/config.hpp"

namespace the_sean {

/// A textured rectangle: points origin + a axis_u + b axis_v, a in [0, size_u], b in [0, size_v].
/// Two-sided. Texture coordinates (texels) = (a + tex_offset_u_m, b + tex_offset_v_m) / texel_m +
/// (tex_u0, tex_v0); AssignTextureScales folds the metric offsets into tex_u0/tex_v0.
struct ScenePlane {
  Vec3 origin = Vec3::Zero();
  Vec3 axis_u = Vec3::UnitX();  ///< unit
  Vec3 axis_v = Vec3::UnitY();  ///< unit, orthogonal to axis_u
  double size_u = 1.0, size_v = 1.0;  ///< [m]
  int texture = 0;              ///< index into the scene's texture bank; -1 = uniform (log_gain only)
  int group = -1;               ///< planes of one group share one texel size (continuous texture)
  double tex_u0 = 0.0, tex_v0 = 0.0;  ///< random texture offset [texels]
  double tex_offset_u_m = 0.0, tex_offset_v_m = 0.0;  ///< metric offset shared by a group (continuity) [m]
  double texel_m = 0.0;         ///< texel size [m] (AssignTextureScales)
  double log_gain = 0.0;        ///< added log intensity (shading)
  double contrast = 1.0;        ///< log-contrast scale around the texture mean
  std::string name;

  Vec3 normal() const { return axis_u.cross(axis_v); }
  /// Euclidean distance from p to the rectangle.
  double Distance(const Vec3& p) const;
};

struct Scene {
  std::string kind;
  std::vector<ScenePlane> planes;
  double sky_log = 0.0;   ///< log intensity of rays that hit nothing
  double near_m = 0.0;    ///< placement clearance: no surface is closer to a camera centre of the path
};

enum class SceneKind { kRpgBox, kRpgMonitor, kRpgBin, kRpgDesk, kMvsecRoom, kDsecStreet };
const EnumNames<SceneKind>& SceneKindNames();  // rpg_box|rpg_monitor|rpg_bin|rpg_desk|mvsec_room|dsec_street

struct SceneOptions {
  static constexpr bool kIsOptions = true;
  double near_m = 0.5;               ///< clearance from every camera position to every surface [m]
  // RPG tabletop scenes.
  double target_distance_m = 1.2;    ///< objects stand around this distance along the mean view [m]
  double support_distance_m = 1.7;   ///< the mean viewing ray meets the support plane here [m]
  double room_half_width_m = 1.6;    ///< side walls at this lateral distance from the mean position [m]
  double back_wall_margin_m = 0.9;   ///< back wall this far behind the support hit point (horizontal) [m]
  int num_objects = 6;               ///< objects besides the kind's fixed furniture
  // MVSEC room.
  double room_margin_m = 1.6;        ///< walls / floor / ceiling clearance from the flight's bounding box [m]
  double room_front_margin_m = 2.0;  ///< clearance in the mean viewing direction [m]
  // DSEC street.
  double camera_height_m = 1.6;      ///< camera above the road [m] (assumed roof mount)
  double setback_min_m = 6.0;        ///< facade distance from the path, per segment [m]
  double setback_max_m = 11.0;
  double facade_height_min_m = 8.0;
  double facade_height_max_m = 24.0;
  double facade_gap_prob = 0.12;     ///< probability that a segment side has no facade (side street)
  double car_offset_m = 3.4;         ///< parked-car centre line from the path [m]
  double car_prob = 0.5;             ///< probability that a 6 m parking slot holds a car
  double pole_spacing_m = 25.0;      ///< mean spacing of poles along each kerb [m]
  double segment_max_m = 20.0;       ///< straight segment length limit [m]
  double segment_max_turn_deg = 6.0; ///< heading change limit within a segment [deg]
  double extend_ahead_m = 150.0;     ///< street continued straight beyond the end of the path [m]
  double extend_behind_m = 40.0;     ///< and before its start [m]

  template <class V>
  void Visit(V& v) {
    v("near_m", near_m);
    v("target_distance_m", target_distance_m);
    v("support_distance_m", support_distance_m);
    v("room_half_width_m", room_half_width_m);
    v("back_wall_margin_m", back_wall_margin_m);
    v("num_objects", num_objects);
    v("room_margin_m", room_margin_m);
    v("room_front_margin_m", room_front_margin_m);
    v("camera_height_m", camera_height_m);
    v("setback_min_m", setback_min_m);
    v("setback_max_m", setback_max_m);
    v("facade_height_min_m", facade_height_min_m);
    v("facade_height_max_m", facade_height_max_m);
    v("facade_gap_prob", facade_gap_prob);
    v("car_offset_m", car_offset_m);
    v("car_prob", car_prob);
    v("pole_spacing_m", pole_spacing_m);
    v("segment_max_m", segment_max_m);
    v("segment_max_turn_deg", segment_max_turn_deg);
    v("extend_ahead_m", extend_ahead_m);
    v("extend_behind_m", extend_behind_m);
  }
  void Check(const std::string& path) const;
};

/// The SceneOptions keys that the builder of `kind` reads: near_m and the kind's own group (RPG:
/// target/support distances, room half width, back wall margin, num_objects; MVSEC room: the room
/// margins and num_objects; DSEC street: camera height, setbacks, facades, cars, poles, segments,
/// extensions).
const std::vector<std::string>& SceneKeysOf(SceneKind kind);
/// Throws ConfigError naming the first option that `kind` does not read but that differs from its
/// default (it would be ignored silently), with the keys the kind does read.
void CheckSceneOptionsForKind(const SceneOptions& options, SceneKind kind, const std::string& path);

/// Adds the faces of a box standing on its base: centre of the base `base`, local axes ex (length),
/// ey (depth) horizontal and `up`, sizes (lx, ly, lz). `bottom` adds the base face, `top` the lid.
void AddBox(Scene* scene, const Vec3& base, const Vec3& ex, const Vec3& up, double lx, double ly, double lz,
            int texture, double log_gain, const std::string& name, bool top = true, bool bottom = false);
/// Adds one rectangle with a random texture offset.
ScenePlane MakeRect(const Vec3& origin, const Vec3& axis_u, const Vec3& axis_v, double size_u, double size_v,
                    int texture, const std::string& name);

/// Builds the scene of `kind` around camera poses T_world_left sampled along the path (the first
/// and last define where the street starts and ends). Deterministic in `seed`; `num_textures` is
/// the bank size planes choose from.
Scene BuildScene(SceneKind kind, const std::vector<SE3>& path, const SceneOptions& options, uint64_t seed,
                 int num_textures);

/// Smallest distance from any of `positions` to the scene's surfaces.
double MinDistance(const Scene& scene, const std::vector<Vec3>& positions);

/// Texel sizes: texel_m = texel_px * d_near * alpha_min per plane, d_near from `plane_near_m`
/// (nearest observed distance of each plane, +inf if never seen; planes of one group share the
/// smallest); texture offsets are reduced modulo the period.
void AssignTextureScales(Scene* scene, const std::vector<double>& plane_near_m, double alpha_min_rad, double texel_px,
                         int texture_size, double fallback_near_m);

}  // namespace the_sean
