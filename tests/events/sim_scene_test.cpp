// Scene builders: which SceneOptions keys each scene kind reads (the list behind the config check
// that rejects a key the preset's kind would ignore), against the builders' actual behaviour.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "the_sean/events/sim/scene.hpp"
#include "the_sean/util/error.hpp"

namespace the_sean {
namespace {

// Camera poses T_world_cam (x right, y down, z forward) moving forward along +z with a yaw that
// follows the heading; `curve` is the heading change per metre [rad/m]. Yaw varies along the path,
// so the up direction the builders estimate from the camera x axes is -y.
std::vector<SE3> Path(double length_m, double curve, double yaw_wobble) {
  std::vector<SE3> path;
  Vec3 p = Vec3::Zero();
  double heading = 0.0;
  const int n = 200;
  for (int i = 0; i <= n; ++i) {
    const double yaw = heading + yaw_wobble * std::sin(0.1 * i);
    SE3 T = SE3::Identity();
    T.linear() = Eigen::AngleAxisd(yaw, -Vec3::UnitY()).toRotationMatrix();
    T.translation() = p;
    path.push_back(T);
    const double ds = length_m / n;
    p += ds * Vec3(std::sin(heading), 0.0, std::cos(heading));
    heading += curve * ds;
  }
  return path;
}

bool SameScene(const Scene& a, const Scene& b) {
  if (a.planes.size() != b.planes.size() || a.near_m != b.near_m || a.sky_log != b.sky_log) return false;
  for (std::size_t i = 0; i < a.planes.size(); ++i) {
    const ScenePlane &p = a.planes[i], &q = b.planes[i];
    if (p.origin != q.origin || p.axis_u != q.axis_u || p.axis_v != q.axis_v || p.size_u != q.size_u ||
        p.size_v != q.size_v || p.texture != q.texture || p.log_gain != q.log_gain || p.name != q.name) {
      return false;
    }
  }
  return true;
}

struct KeyNames {
  std::vector<std::string> keys;
  template <class T>
  void operator()(const char* key, T&) {
    keys.push_back(key);
  }
};

// Every SceneOptions key with a changed value that passes Check() (visited by name).
struct Perturb {
  std::string only;
  template <class T>
  void operator()(const char* key, T& value) {
    if (key != only) return;
    static const std::map<std::string, double> kNew = {
        // all kinds
        {"near_m", 0.8},
        // RPG tabletop
        {"target_distance_m", 1.6}, {"support_distance_m", 2.2}, {"room_half_width_m", 2.0},
        {"back_wall_margin_m", 1.4}, {"num_objects", 9},
        // MVSEC room
        {"room_margin_m", 2.1}, {"room_front_margin_m", 2.6},
        // DSEC street
        {"camera_height_m", 2.0}, {"setback_min_m", 7.5}, {"setback_max_m", 14.0}, {"facade_height_min_m", 11.0},
        {"facade_height_max_m", 30.0}, {"facade_gap_prob", 0.6}, {"car_offset_m", 4.0}, {"car_prob", 0.9},
        {"pole_spacing_m", 9.0}, {"segment_max_m", 12.0}, {"segment_max_turn_deg", 2.0}, {"extend_ahead_m", 100.0},
        {"extend_behind_m", 20.0}};
    const auto it = kNew.find(key);
    ASSERT_NE(it, kNew.end()) << "no test value for scene." << key;
    value = static_cast<T>(it->second);
  }
};

TEST(Scene, EachKindReadsExactlyItsListedKeys) {
  struct Case {
    SceneKind kind;
    std::vector<SE3> path;
  };
  // RPG (all four tabletop kinds): 0.6 m hand-held sweep; MVSEC: 4 m flight; DSEC: 60 m drive turning by 40 degrees.
  const std::vector<Case> cases = {{SceneKind::kRpgBox, Path(0.6, 0.0, 0.3)},
                                   {SceneKind::kRpgMonitor, Path(0.6, 0.0, 0.3)},
                                   {SceneKind::kRpgBin, Path(0.6, 0.0, 0.3)},
                                   {SceneKind::kRpgDesk, Path(0.6, 0.0, 0.3)},
                                   {SceneKind::kMvsecRoom, Path(4.0, 0.1, 0.3)},
                                   {SceneKind::kDsecStreet, Path(60.0, 0.012, 0.02)}};
  SceneOptions defaults;
  KeyNames names;
  defaults.Visit(names);
  const std::vector<std::string>& keys = names.keys;
  for (const Case& c : cases) {
    const char* kind = EnumToString(c.kind, SceneKindNames());
    const Scene base = BuildScene(c.kind, c.path, defaults, 7, 4);
    ASSERT_FALSE(base.planes.empty()) << kind;
    const std::vector<std::string>& listed = SceneKeysOf(c.kind);
    for (const std::string& key : keys) {
      SceneOptions o;
      Perturb p{key};
      o.Visit(p);
      ASSERT_NO_THROW(o.Check("scene")) << key;
      const bool reads = !SameScene(BuildScene(c.kind, c.path, o, 7, 4), base);
      const bool is_listed = std::find(listed.begin(), listed.end(), key) != listed.end();
      EXPECT_EQ(reads, is_listed) << "scene kind " << kind << ", key " << key
                                  << (reads ? ": changes the scene but is not listed" : ": listed but ignored");
      // The config check agrees with the list: a changed unlisted key is an error naming it.
      if (is_listed) {
        EXPECT_NO_THROW(CheckSceneOptionsForKind(o, c.kind, "scene")) << kind << " " << key;
      } else {
        EXPECT_THROW(CheckSceneOptionsForKind(o, c.kind, "scene"), ConfigError) << kind << " " << key;
      }
    }
  }
}

}  // namespace
}  // namespace the_sean
