#include "the_sean/events/sim/scene.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/ranges.h>

#include "the_sean/util/error.hpp"
#include "the_sean/util/log.hpp"
#include "the_sean/util/rng.hpp"

namespace the_sean {

const EnumNames<SceneKind>& SceneKindNames() {
  static const EnumNames<SceneKind> names = {{SceneKind::kRpgBox, "rpg_box"},     {SceneKind::kRpgMonitor, "rpg_monitor"},
                                             {SceneKind::kRpgBin, "rpg_bin"},     {SceneKind::kRpgDesk, "rpg_desk"},
                                             {SceneKind::kMvsecRoom, "mvsec_room"}, {SceneKind::kDsecStreet, "dsec_street"}};
  return names;
}

void SceneOptions::Check(const std::string& path) const {
  // Sizes beyond 1 km make no twin of these datasets (DSEC: 4-80 m, 150 m ahead); at 1e12 m the
  // scene survey did not finish.
  constexpr double kMax = 1000.0;
#define TSB_CHECK_METRES(field, lo)                                                              \
  TSB_CHECK_OPTION((field) > (lo) && (field) <= kMax, path, field, "in (" #lo ", 1000] m")
#define TSB_CHECK_METRES_GE(field, lo)                                                           \
  TSB_CHECK_OPTION((field) >= (lo) && (field) <= kMax, path, field, "in [" #lo ", 1000] m")
  TSB_CHECK_METRES(near_m, 0.0);
  TSB_CHECK_METRES(target_distance_m, 0.0);
  TSB_CHECK_METRES(support_distance_m, 0.0);
  TSB_CHECK_METRES(room_half_width_m, 0.0);
  TSB_CHECK_METRES(back_wall_margin_m, 0.0);
  TSB_CHECK_RANGE(path, num_objects, 0, 200);
  TSB_CHECK_METRES(room_margin_m, 0.0);
  TSB_CHECK_METRES(room_front_margin_m, 0.0);
  TSB_CHECK_METRES(camera_height_m, 0.0);
  TSB_CHECK_METRES(setback_min_m, car_offset_m + 1.5);
  TSB_CHECK_METRES_GE(setback_max_m, setback_min_m);
  TSB_CHECK_METRES(facade_height_min_m, 0.0);
  TSB_CHECK_METRES_GE(facade_height_max_m, facade_height_min_m);
  TSB_CHECK_RANGE(path, facade_gap_prob, 0.0, 1.0);
  TSB_CHECK_METRES(car_offset_m, 1.0);
  TSB_CHECK_RANGE(path, car_prob, 0.0, 1.0);
  TSB_CHECK_METRES(pole_spacing_m, 1.0);
  TSB_CHECK_METRES_GE(segment_max_m, 2.0);
  TSB_CHECK_RANGE(path, segment_max_turn_deg, 0.5, 45.0);
  TSB_CHECK_METRES_GE(extend_ahead_m, 0.0);
  TSB_CHECK_METRES_GE(extend_behind_m, 0.0);
#undef TSB_CHECK_METRES
#undef TSB_CHECK_METRES_GE
}

namespace {
// (key, value text) of every option, in Visit order.
struct OptionTexts {
  std::vector<std::pair<std::string, std::string>> items;
  template <class T>
  void operator()(const char* key, const T& value) {
    items.emplace_back(key, internal::ValueText(value));
  }
};
}  // namespace

const std::vector<std::string>& SceneKeysOf(SceneKind kind) {
  static const std::vector<std::string> rpg = {"near_m",           "target_distance_m",  "support_distance_m",
                                               "room_half_width_m", "back_wall_margin_m", "num_objects"};
  static const std::vector<std::string> mvsec = {"near_m", "room_margin_m", "room_front_margin_m", "num_objects"};
  static const std::vector<std::string> dsec = {
      "near_m",          "camera_height_m", "setback_min_m",  "setback_max_m",        "facade_height_min_m",
      "facade_height_max_m", "facade_gap_prob", "car_offset_m", "car_prob",           "pole_spacing_m",
      "segment_max_m",   "segment_max_turn_deg", "extend_ahead_m", "extend_behind_m"};
  switch (kind) {
    case SceneKind::kMvsecRoom:
      return mvsec;
    case SceneKind::kDsecStreet:
      return dsec;
    default:
      return rpg;
  }
}

void CheckSceneOptionsForKind(const SceneOptions& options, SceneKind kind, const std::string& path) {
  OptionTexts set, def;
  SceneOptions given = options, d;
  given.Visit(set);
  d.Visit(def);
  const std::vector<std::string>& keys = SceneKeysOf(kind);
  for (std::size_t i = 0; i < set.items.size(); ++i) {
    const std::string& key = set.items[i].first;
    if (set.items[i].second == def.items[i].second || std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
    throw ConfigError(fmt::format("option {} = {} is not used by scene kind {} (it reads {}); remove it",
                                  JoinKey(path, key), set.items[i].second, EnumToString(kind, SceneKindNames()),
                                  fmt::join(keys, "|")));
  }
}

double ScenePlane::Distance(const Vec3& p) const {
  const Vec3 q = p - origin;
  const double a = q.dot(axis_u), b = q.dot(axis_v), c = q.dot(normal());
  const double da = a < 0.0 ? -a : (a > size_u ? a - size_u : 0.0);
  const double db = b < 0.0 ? -b : (b > size_v ? b - size_v : 0.0);
  return std::sqrt(da * da + db * db + c * c);
}

ScenePlane MakeRect(const Vec3& origin, const Vec3& axis_u, const Vec3& axis_v, double size_u, double size_v,
                    int texture, const std::string& name) {
  ScenePlane p;
  p.origin = origin;
  p.axis_u = axis_u.normalized();
  p.axis_v = (axis_v - p.axis_u * p.axis_u.dot(axis_v)).normalized();
  p.size_u = size_u;
  p.size_v = size_v;
  p.texture = texture;
  p.name = name;
  return p;
}

void AddBox(Scene* scene, const Vec3& base, const Vec3& ex_in, const Vec3& up_in, double lx, double ly, double lz,
            int texture, double log_gain, const std::string& name, bool top, bool bottom) {
  const Vec3 up = up_in.normalized();
  const Vec3 ex = (ex_in - up * up.dot(ex_in)).normalized();
  const Vec3 ey = up.cross(ex);
  const Vec3 c0 = base - 0.5 * lx * ex - 0.5 * ly * ey;  // base corner
  auto add = [&](const Vec3& o, const Vec3& u, const Vec3& v, double su, double sv, const char* face) {
    ScenePlane p = MakeRect(o, u, v, su, sv, texture, name + "." + face);
    p.log_gain = log_gain;
    scene->planes.push_back(p);
  };
  add(c0, ex, up, lx, lz, "front");                   // y = -ly/2
  add(c0 + ly * ey, ex, up, lx, lz, "back");          // y = +ly/2
  add(c0, ey, up, ly, lz, "left");                    // x = -lx/2
  add(c0 + lx * ex, ey, up, ly, lz, "right");         // x = +lx/2
  if (top) add(c0 + lz * up, ex, ey, lx, ly, "top");
  if (bottom) add(c0, ex, ey, lx, ly, "bottom");
}

double MinDistance(const Scene& scene, const std::vector<Vec3>& positions) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& pl : scene.planes) {
    for (const auto& p : positions) best = std::min(best, pl.Distance(p));
  }
  return best;
}

void AssignTextureScales(Scene* scene, const std::vector<double>& plane_near_m, double alpha_min_rad, double texel_px,
                         int texture_size, double fallback_near_m) {
  TSB_ASSERT(plane_near_m.size() == scene->planes.size());
  std::vector<double> near = plane_near_m;
  for (double& d : near) {
    if (!std::isfinite(d)) d = fallback_near_m;
  }
  // Groups share the smallest distance of their members.
  std::vector<std::pair<int, double>> group_near;
  for (std::size_t i = 0; i < near.size(); ++i) {
    const int g = scene->planes[i].group;
    if (g < 0) continue;
    auto it = std::find_if(group_near.begin(), group_near.end(), [g](const auto& x) { return x.first == g; });
    if (it == group_near.end()) {
      group_near.emplace_back(g, near[i]);
    } else {
      it->second = std::min(it->second, near[i]);
    }
  }
  const double n = texture_size;
  for (std::size_t i = 0; i < near.size(); ++i) {
    ScenePlane& p = scene->planes[i];
    double d = near[i];
    if (p.group >= 0) {
      for (const auto& g : group_near) {
        if (g.first == p.group) d = g.second;
      }
    }
    p.texel_m = texel_px * d * alpha_min_rad;
    auto fold = [&](double frac, double metric) {
      double t = std::fmod(frac * n + metric / p.texel_m, n);
      if (t < 0.0) t += n;
      return t;
    };
    p.tex_u0 = fold(p.tex_u0, p.tex_offset_u_m);
    p.tex_v0 = fold(p.tex_v0, p.tex_offset_v_m);
    p.tex_offset_u_m = 0.0;
    p.tex_offset_v_m = 0.0;
  }
}

// ----------------------------------------------------------------------------------------------
// Builders
// ----------------------------------------------------------------------------------------------
namespace {

struct Frame {
  Vec3 origin, fwd, left, up;  // horizontal forward, left, up
  double pitch_down = 0.0;     // mean view angle below the horizon [rad]
  Vec3 view;                   // mean viewing direction (unit)
};

std::vector<Vec3> Positions(const std::vector<SE3>& path) {
  std::vector<Vec3> p;
  p.reserve(path.size());
  for (const auto& T : path) p.push_back(T.translation());
  return p;
}

// Up = the direction most orthogonal to every camera x axis (cameras are held with little roll),
// signed against the mean image-down axis.
Vec3 EstimateUp(const std::vector<SE3>& path) {
  Mat3 S = Mat3::Zero();
  Vec3 ysum = Vec3::Zero();
  for (const auto& T : path) {
    const Vec3 x = T.linear().col(0);
    S += x * x.transpose();
    ysum += T.linear().col(1);
  }
  Eigen::SelfAdjointEigenSolver<Mat3> es(S);
  Vec3 up = es.eigenvectors().col(0);
  if (up.dot(ysum) > 0.0) up = -up;
  return up.normalized();
}

Frame MeanFrame(const std::vector<SE3>& path) {
  Frame f;
  f.up = EstimateUp(path);
  Vec3 c = Vec3::Zero(), z = Vec3::Zero();
  for (const auto& T : path) {
    c += T.translation();
    z += T.linear().col(2);
  }
  f.origin = c / static_cast<double>(path.size());
  f.view = z.normalized();
  f.fwd = (f.view - f.up * f.up.dot(f.view)).normalized();
  f.left = f.up.cross(f.fwd);
  f.pitch_down = std::asin(std::clamp(-f.view.dot(f.up), -1.0, 1.0));
  return f;
}

// Frame coordinates -> world.
Vec3 At(const Frame& f, double a, double b, double c) { return f.origin + a * f.fwd + b * f.left + c * f.up; }

// Rotates the horizontal forward axis by yaw about up.
Vec3 Yawed(const Frame& f, double yaw) { return std::cos(yaw) * f.fwd + std::sin(yaw) * f.left; }

// Adds planes [first, end) of `candidate` to `scene` if they keep `near` from all positions.
bool AcceptIfClear(Scene* scene, const Scene& candidate, const std::vector<Vec3>& positions, double near) {
  if (MinDistance(candidate, positions) < near) return false;
  scene->planes.insert(scene->planes.end(), candidate.planes.begin(), candidate.planes.end());
  return true;
}

// A box on the support, pushed away from the cameras (along `push`) until it keeps `near`.
bool PlaceBox(Scene* scene, const std::vector<Vec3>& pos, double near, Vec3 base, const Vec3& ex, const Vec3& up,
              double lx, double ly, double lz, int tex, double gain, const std::string& name, const Vec3& push,
              bool top = true) {
  for (int step = 0; step < 30; ++step) {
    Scene cand;
    AddBox(&cand, base, ex, up, lx, ly, lz, tex, gain, name, top, false);
    if (AcceptIfClear(scene, cand, pos, near)) return true;
    base += 0.05 * push;
  }
  LogDebug("scene: dropped {} (closer than {} m to the path)", name, near);
  return false;
}

void AddRoomShell(Scene* s, const Frame& f, double a0, double a1, double b0, double b1, double c0, double c1,
                  Rng* rng, int ntex) {
  auto tex = [&]() { return static_cast<int>(rng->UniformInt(static_cast<uint64_t>(ntex))); };
  auto gain = [&]() { return rng->Uniform(-0.25, 0.25); };
  auto push = [&](ScenePlane p) {
    p.log_gain = gain();
    s->planes.push_back(p);
  };
  const double la = a1 - a0, lb = b1 - b0, lc = c1 - c0;
  push(MakeRect(At(f, a0, b0, c0), f.fwd, f.left, la, lb, tex(), "floor"));
  push(MakeRect(At(f, a0, b0, c1), f.fwd, f.left, la, lb, tex(), "ceiling"));
  push(MakeRect(At(f, a1, b0, c0), f.left, f.up, lb, lc, tex(), "wall.front"));
  push(MakeRect(At(f, a0, b0, c0), f.left, f.up, lb, lc, tex(), "wall.back"));
  push(MakeRect(At(f, a0, b0, c0), f.fwd, f.up, la, lc, tex(), "wall.right"));
  push(MakeRect(At(f, a0, b1, c0), f.fwd, f.up, la, lc, tex(), "wall.left"));
}

// ---------------------------------- RPG tabletop scenes ----------------------------------------
Scene BuildRpg(SceneKind kind, const std::vector<SE3>& path, const SceneOptions& o, Rng* rng, int ntex) {
  TSB_ENSURE(o.target_distance_m > o.near_m && o.room_half_width_m > o.near_m, ConfigError,
             "scene: target_distance_m ({}) and room_half_width_m ({}) must exceed near_m ({})", o.target_distance_m,
             o.room_half_width_m, o.near_m);
  Scene s;
  s.kind = EnumToString(kind, SceneKindNames());
  const auto pos = Positions(path);
  const Frame f = MeanFrame(path);
  // Heights of the cameras relative to the mean position.
  double cmin = std::numeric_limits<double>::infinity(), cmax = -cmin, amax = -cmin;
  for (const auto& p : pos) {
    cmin = std::min(cmin, (p - f.origin).dot(f.up));
    cmax = std::max(cmax, (p - f.origin).dot(f.up));
    amax = std::max(amax, (p - f.origin).dot(f.fwd));
  }
  const double sin_p = std::max(std::sin(f.pitch_down), 0.25);
  const double cos_p = std::sqrt(1.0 - sin_p * sin_p);
  // Support plane (floor of the room): the mean viewing ray meets it at support_distance_m.
  const double c_support = std::min(-o.support_distance_m * sin_p, cmin - o.near_m);
  const double a_support = -c_support / sin_p * cos_p;
  const double a_back = std::max(a_support + o.back_wall_margin_m, amax + o.near_m + 0.5);
  const double c_ceiling = std::max(c_support + 2.4, cmax + 0.9);
  AddRoomShell(&s, f, -1.5, a_back, -o.room_half_width_m, o.room_half_width_m, c_support, c_ceiling, rng, ntex);
  const std::size_t shell = s.planes.size();

  // Where the objects stand: around the target point projected onto the support.
  const double a_t = o.target_distance_m * cos_p;
  auto tex = [&]() { return static_cast<int>(rng->UniformInt(static_cast<uint64_t>(ntex))); };
  auto gain = [&]() { return rng->Uniform(-0.3, 0.3); };
  const Vec3 push = f.fwd;
  auto base_at = [&](double a, double b, double dc = 0.0) { return At(f, a, b, c_support + dc); };
  struct Footprint { double a, b, r; };
  std::vector<Footprint> used;
  auto free_spot = [&](double r, double* a, double* b) {
    for (int tries = 0; tries < 60; ++tries) {
      const double ca = a_t + rng->Uniform(-0.45, 0.7), cb = rng->Uniform(-0.75, 0.75);
      bool ok = true;
      for (const auto& u : used) ok = ok && std::hypot(ca - u.a, cb - u.b) > r + u.r;
      if (ok) {
        *a = ca;
        *b = cb;
        used.push_back({ca, cb, r});
        return true;
      }
    }
    return false;
  };
  auto random_box = [&](const std::string& name, double smin, double smax, double hmin, double hmax) {
    const double lx = rng->Uniform(smin, smax), ly = rng->Uniform(smin, smax), lz = rng->Uniform(hmin, hmax);
    double a, b;
    if (!free_spot(0.5 * std::hypot(lx, ly), &a, &b)) return;
    const Vec3 ex = Yawed(f, rng->Uniform(-0.5, 0.5));
    const std::size_t before = s.planes.size();
    if (!PlaceBox(&s, pos, o.near_m, base_at(a, b), ex, f.up, lx, ly, lz, tex(), gain(), name, push)) return;
    // Sometimes a smaller box on top.
    if (rng->Uniform() < 0.35 && s.planes.size() > before) {
      const double sx = lx * rng->Uniform(0.4, 0.8), sy = ly * rng->Uniform(0.4, 0.8), sz = rng->Uniform(0.06, 0.25);
      PlaceBox(&s, pos, o.near_m, base_at(a, b, lz), Yawed(f, rng->Uniform(-0.6, 0.6)), f.up, sx, sy, sz, tex(),
               gain(), name + "_top", push);
    }
  };

  switch (kind) {
    case SceneKind::kRpgBox:
      for (int i = 0; i < o.num_objects; ++i) random_box("box" + std::to_string(i), 0.15, 0.5, 0.1, 0.5);
      break;
    case SceneKind::kRpgMonitor: {
      // Monitor on a stand facing the cameras, keyboard in front, small items around.
      const double am = a_t + 0.25;
      used.push_back({am, 0.0, 0.35});
      const Vec3 ex = Yawed(f, rng->Uniform(-0.15, 0.15));
      PlaceBox(&s, pos, o.near_m, base_at(am, 0.0), ex, f.up, 0.22, 0.16, 0.12, tex(), gain(), "monitor_stand", push);
      PlaceBox(&s, pos, o.near_m, base_at(am, 0.0, 0.12), ex, f.up, 0.58, 0.05, 0.36, tex(), 0.35, "monitor", push);
      used.push_back({a_t - 0.15, 0.0, 0.2});
      PlaceBox(&s, pos, o.near_m, base_at(a_t - 0.15, 0.0), ex, f.up, 0.45, 0.16, 0.03, tex(), gain(), "keyboard", push);
      PlaceBox(&s, pos, o.near_m, base_at(a_t - 0.15, -0.35), ex, f.up, 0.07, 0.11, 0.035, tex(), gain(), "mouse", push);
      for (int i = 0; i < o.num_objects / 2; ++i) random_box("item" + std::to_string(i), 0.08, 0.3, 0.06, 0.35);
      break;
    }
    case SceneKind::kRpgBin: {
      // An open bin (no lid: the cameras look into it) and boxes around it.
      used.push_back({a_t, 0.0, 0.3});
      PlaceBox(&s, pos, o.near_m, base_at(a_t, 0.0), Yawed(f, rng->Uniform(-0.4, 0.4)), f.up, 0.38, 0.38, 0.45, tex(),
               gain(), "bin", push, /*top=*/false);
      for (int i = 0; i < o.num_objects - 1; ++i) random_box("box" + std::to_string(i), 0.15, 0.45, 0.1, 0.45);
      break;
    }
    case SceneKind::kRpgDesk: {
      // Books, a lamp, papers lying flat, a laptop.
      double a, b;
      if (free_spot(0.2, &a, &b)) {
        double h = 0.0;
        for (int k = 0; k < 3; ++k) {
          const double lz = rng->Uniform(0.025, 0.05);
          PlaceBox(&s, pos, o.near_m, base_at(a, b, h), Yawed(f, rng->Uniform(-0.3, 0.3)), f.up,
                   rng->Uniform(0.18, 0.3), rng->Uniform(0.13, 0.22), lz, tex(), gain(), "book" + std::to_string(k), push);
          h += lz;
        }
      }
      if (free_spot(0.12, &a, &b)) {
        PlaceBox(&s, pos, o.near_m, base_at(a, b), f.fwd, f.up, 0.15, 0.15, 0.02, tex(), gain(), "lamp_base", push);
        PlaceBox(&s, pos, o.near_m, base_at(a, b, 0.02), f.fwd, f.up, 0.03, 0.03, 0.4, tex(), gain(), "lamp_arm", push);
        PlaceBox(&s, pos, o.near_m, base_at(a, b, 0.42), f.fwd, f.up, 0.2, 0.1, 0.08, tex(), gain(), "lamp_head", push);
      }
      for (int k = 0; k < 3; ++k) {
        double pa, pb;
        if (!free_spot(0.18, &pa, &pb)) continue;
        const Vec3 ex = Yawed(f, rng->Uniform(-0.8, 0.8));
        const Vec3 ey = f.up.cross(ex);
        ScenePlane paper = MakeRect(base_at(pa, pb, 0.002) - 0.105 * ex - 0.15 * ey, ex, ey, 0.21, 0.297, tex(),
                                    "paper" + std::to_string(k));
        paper.log_gain = 0.4;
        Scene cand;
        cand.planes.push_back(paper);
        AcceptIfClear(&s, cand, pos, o.near_m);
      }
      if (free_spot(0.25, &a, &b)) {
        const Vec3 ex = Yawed(f, rng->Uniform(-0.3, 0.3));
        PlaceBox(&s, pos, o.near_m, base_at(a, b), ex, f.up, 0.33, 0.23, 0.02, tex(), gain(), "laptop_base", push);
        // Screen hinged at the back edge, opened 105 degrees.
        const Vec3 ey = f.up.cross(ex);
        const double open = 105.0 * M_PI / 180.0;
        const Vec3 dir = std::cos(M_PI - open) * ey + std::sin(M_PI - open) * f.up;
        ScenePlane screen = MakeRect(base_at(a, b, 0.02) + 0.115 * ey - 0.165 * ex, ex, dir, 0.33, 0.22, tex(), "laptop_screen");
        screen.log_gain = 0.3;
        Scene cand;
        cand.planes.push_back(screen);
        AcceptIfClear(&s, cand, pos, o.near_m);
      }
      for (int i = 0; i < o.num_objects - 3; ++i) random_box("item" + std::to_string(i), 0.08, 0.3, 0.05, 0.3);
      break;
    }
    default:
      TSB_ASSERT(false);
  }
  TSB_ENSURE(s.planes.size() > shell, ConfigError,
             "scene {}: no object could be placed {} m away from the path (options scene.num_objects = {}, "
             "scene.near_m = {})",
             s.kind, o.near_m, o.num_objects, o.near_m);
  s.sky_log = std::log(0.5);
  return s;
}

// ---------------------------------- MVSEC room ----------------------------------------------
Scene BuildMvsecRoom(const std::vector<SE3>& path, const SceneOptions& o, Rng* rng, int ntex) {
  TSB_ENSURE(o.room_margin_m >= o.near_m && o.room_front_margin_m >= o.near_m, ConfigError,
             "scene: room_margin_m ({}) and room_front_margin_m ({}) must be >= near_m ({})", o.room_margin_m,
             o.room_front_margin_m, o.near_m);
  Scene s;
  s.kind = "mvsec_room";
  const auto pos = Positions(path);
  Frame f = MeanFrame(path);
  double a0 = 1e9, a1 = -1e9, b0 = 1e9, b1 = -1e9, c0 = 1e9, c1 = -1e9;
  for (const auto& p : pos) {
    const Vec3 q = p - f.origin;
    a0 = std::min(a0, q.dot(f.fwd));
    a1 = std::max(a1, q.dot(f.fwd));
    b0 = std::min(b0, q.dot(f.left));
    b1 = std::max(b1, q.dot(f.left));
    c0 = std::min(c0, q.dot(f.up));
    c1 = std::max(c1, q.dot(f.up));
  }
  const double m = o.room_margin_m;
  const double ra0 = a0 - m, ra1 = a1 + o.room_front_margin_m, rb0 = b0 - m, rb1 = b1 + m, rc0 = c0 - m, rc1 = c1 + m;
  AddRoomShell(&s, f, ra0, ra1, rb0, rb1, rc0, rc1, rng, ntex);
  auto tex = [&]() { return static_cast<int>(rng->UniformInt(static_cast<uint64_t>(ntex))); };
  auto gain = [&]() { return rng->Uniform(-0.3, 0.3); };
  // Posters on the walls (2 cm proud): extra occlusion-free edges at wall depth.
  const struct { Vec3 o, u, v; double lu, lv; } walls[] = {
      {At(f, ra1 - 0.02, rb0, rc0), f.left, f.up, rb1 - rb0, rc1 - rc0},
      {At(f, ra0 + 0.02, rb0, rc0), f.left, f.up, rb1 - rb0, rc1 - rc0},
      {At(f, ra0, rb0 + 0.02, rc0), f.fwd, f.up, ra1 - ra0, rc1 - rc0},
      {At(f, ra0, rb1 - 0.02, rc0), f.fwd, f.up, ra1 - ra0, rc1 - rc0}};
  int n_poster = 0;
  for (const auto& w : walls) {
    for (int k = 0; k < 3; ++k) {
      const double su = rng->Uniform(0.6, 1.8), sv = rng->Uniform(0.5, 1.4);
      const double pu = rng->Uniform(0.0, std::max(0.0, w.lu - su)), pv = rng->Uniform(0.3, std::max(0.3, w.lv - sv - 0.3));
      ScenePlane p = MakeRect(w.o + pu * w.u + pv * w.v, w.u, w.v, su, sv, tex(), "poster" + std::to_string(n_poster++));
      p.log_gain = gain();
      Scene cand;
      cand.planes.push_back(p);
      AcceptIfClear(&s, cand, pos, o.near_m);
    }
  }
  // Pillars near the corners (floor to ceiling).
  const double corners[4][2] = {{ra0 + 0.6, rb0 + 0.6}, {ra0 + 0.6, rb1 - 0.6}, {ra1 - 0.6, rb0 + 0.6}, {ra1 - 0.6, rb1 - 0.6}};
  for (int k = 0; k < 4; ++k) {
    if (rng->Uniform() < 0.4) continue;
    Scene cand;
    AddBox(&cand, At(f, corners[k][0], corners[k][1], rc0), Yawed(f, rng->Uniform(-0.3, 0.3)), f.up, 0.45, 0.45,
           rc1 - rc0, tex(), gain(), "pillar" + std::to_string(k), false, false);
    AcceptIfClear(&s, cand, pos, o.near_m);
  }
  // Boxes, stacks and a table on the floor, away from the flight.
  int placed = 0;
  for (int tries = 0; tries < 40 * std::max(1, o.num_objects) && placed < o.num_objects; ++tries) {
    const double lx = rng->Uniform(0.4, 1.3), ly = rng->Uniform(0.4, 1.3), lz = rng->Uniform(0.3, 1.4);
    const double a = rng->Uniform(ra0 + 0.5 * lx, ra1 - 0.5 * lx), b = rng->Uniform(rb0 + 0.5 * ly, rb1 - 0.5 * ly);
    Scene cand;
    AddBox(&cand, At(f, a, b, rc0), Yawed(f, rng->Uniform(-0.8, 0.8)), f.up, lx, ly, lz, tex(), gain(),
           "crate" + std::to_string(placed), true, false);
    if (rng->Uniform() < 0.3) {
      AddBox(&cand, At(f, a, b, rc0 + lz), Yawed(f, rng->Uniform(-0.8, 0.8)), f.up, lx * 0.6, ly * 0.6,
             rng->Uniform(0.2, 0.6), tex(), gain(), "crate" + std::to_string(placed) + "_top", true, false);
    }
    if (AcceptIfClear(&s, cand, pos, o.near_m)) ++placed;
  }
  s.sky_log = std::log(0.5);
  return s;
}

// ---------------------------------- DSEC street ---------------------------------------------
struct Polyline {
  std::vector<Vec3> p;
  std::vector<double> s;  // arc length
  Vec3 At(double x) const {
    if (x <= s.front()) return p.front();
    if (x >= s.back()) return p.back();
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), x) - s.begin());
    const double w = (x - s[i - 1]) / (s[i] - s[i - 1]);
    return p[i - 1] + w * (p[i] - p[i - 1]);
  }
  Vec3 Tangent(double x) const {
    const double h = 2.0;
    return (At(std::min(x + h, s.back())) - At(std::max(x - h, s.front()))).normalized();
  }
};

Polyline ResampledPath(const std::vector<Vec3>& pos, double extend_behind, double extend_ahead, double step) {
  // Drop samples closer than 5 cm (standing still), then resample every `step` metres of arc.
  std::vector<Vec3> q;
  for (const auto& p : pos) {
    if (q.empty() || (p - q.back()).norm() > 0.05) q.push_back(p);
  }
  TSB_ENSURE(q.size() >= 2, DataError, "street scene needs a moving path (the camera moves < 5 cm)");
  Polyline raw;
  raw.p = q;
  raw.s.resize(q.size());
  raw.s[0] = 0.0;
  for (std::size_t i = 1; i < q.size(); ++i) raw.s[i] = raw.s[i - 1] + (q[i] - q[i - 1]).norm();
  const Vec3 t0 = raw.Tangent(0.0), t1 = raw.Tangent(raw.s.back());
  Polyline out;
  for (double x = -extend_behind; x <= raw.s.back() + extend_ahead + 1e-9; x += step) {
    Vec3 p;
    if (x < 0.0) {
      p = raw.p.front() + x * t0;
    } else if (x > raw.s.back()) {
      p = raw.p.back() + (x - raw.s.back()) * t1;
    } else {
      p = raw.At(x);
    }
    out.p.push_back(p);
    out.s.push_back(x);
  }
  return out;
}

Scene BuildDsecStreet(const std::vector<SE3>& path, const SceneOptions& o, Rng* rng, int ntex) {
  Scene s;
  s.kind = "dsec_street";
  const auto pos = Positions(path);
  const Vec3 up = EstimateUp(path);
  const Polyline line = ResampledPath(pos, o.extend_behind_m, o.extend_ahead_m, 1.0);
  // Texture 0 is the road's; facades, cars and poles use the others.
  const int road_tex = 0;
  auto tex = [&]() { return ntex > 1 ? 1 + static_cast<int>(rng->UniformInt(static_cast<uint64_t>(ntex - 1))) : 0; };
  const double road_w = 2.0 * o.setback_max_m + 4.0;
  const double road_u0 = rng->Uniform(), road_v0 = rng->Uniform();
  const double max_turn = o.segment_max_turn_deg * M_PI / 180.0;

  // Straight segments [a, b] of the resampled path.
  std::vector<std::pair<std::size_t, std::size_t>> segs;
  for (std::size_t a = 0; a + 1 < line.p.size();) {
    std::size_t b = a + 1;
    while (b + 1 < line.p.size()) {
      const std::size_t nb = b + 1;
      const Vec3 chord = line.p[nb] - line.p[a];
      if (chord.norm() > o.segment_max_m) break;
      const Vec3 d = chord.normalized();
      double dev = 0.0;
      for (std::size_t k = a + 1; k < nb; ++k) {
        const Vec3 r = line.p[k] - line.p[a];
        dev = std::max(dev, (r - d * d.dot(r)).norm());
      }
      const double turn = std::acos(std::clamp(line.Tangent(line.s[a]).dot(line.Tangent(line.s[nb])), -1.0, 1.0));
      if (dev > 0.25 || turn > max_turn) break;
      b = nb;
    }
    segs.emplace_back(a, b);
    a = b;
  }

  struct SideState { bool has = false; double setback = 0.0, height = 0.0; };
  SideState prev[2];
  for (std::size_t si = 0; si < segs.size(); ++si) {
    const auto [a, b] = segs[si];
    const Vec3 pa = line.p[a], pb = line.p[b];
    const double len = (pb - pa).norm();
    const Vec3 d = (pb - pa) / len;
    const Vec3 right = d.cross(up).normalized();
    const Vec3 nrm = right.cross(d).normalized();  // road normal (up, tilted with the slope)
    const Vec3 road_a = pa - o.camera_height_m * nrm;
    // Road, overlapping its neighbours by 0.5 m; one texture group, coordinates continuous in arc length.
    ScenePlane road = MakeRect(road_a - 0.5 * d - 0.5 * road_w * right, d, right, len + 1.0, road_w, road_tex,
                               "road" + std::to_string(si));
    road.group = 0;
    road.tex_u0 = road_u0;
    road.tex_v0 = road_v0;
    road.tex_offset_u_m = line.s[a] - 0.5;
    road.tex_offset_v_m = -0.5 * road_w;
    road.contrast = 0.6;
    road.log_gain = -0.5;
    s.planes.push_back(road);
    // Facades: vertical (perpendicular to the segment), random setback and height per segment.
    const Vec3 fup = (up - d * d.dot(up)).normalized();
    for (int side = 0; side < 2; ++side) {
      const double sgn = side == 0 ? 1.0 : -1.0;
      SideState cur;
      cur.has = rng->Uniform() >= o.facade_gap_prob;
      cur.setback = rng->Uniform(o.setback_min_m, o.setback_max_m);
      cur.height = rng->Uniform(o.facade_height_min_m, o.facade_height_max_m);
      const double gain = rng->Uniform(-0.5, 0.2);
      const Vec3 lat = sgn * right;
      if (cur.has) {
        const Vec3 base = road_a + cur.setback * lat;
        Scene cand;
        cand.planes.push_back(MakeRect(base - 0.15 * d, d, fup, len + 0.3, cur.height, tex(),
                                       "facade" + std::to_string(si) + (side == 0 ? "R" : "L")));
        cand.planes.back().log_gain = gain;
        if (!AcceptIfClear(&s, cand, pos, o.near_m)) cur.has = false;
      }
      // Return walls where the facade line jumps or ends (side streets).
      const Vec3 joint = road_a;
      if (cur.has && prev[side].has && std::abs(cur.setback - prev[side].setback) > 0.3) {
        const double lo = std::min(cur.setback, prev[side].setback), hi = std::max(cur.setback, prev[side].setback);
        Scene cand;
        cand.planes.push_back(MakeRect(joint + lo * lat, lat, fup, hi - lo, std::min(cur.height, prev[side].height), tex(),
                                       "return" + std::to_string(si) + (side == 0 ? "R" : "L")));
        AcceptIfClear(&s, cand, pos, o.near_m);
      } else if (cur.has != prev[side].has && si > 0) {
        const SideState& wall = cur.has ? cur : prev[side];
        Scene cand;
        cand.planes.push_back(MakeRect(joint + wall.setback * lat, lat, fup, 12.0, wall.height, tex(),
                                       "corner" + std::to_string(si) + (side == 0 ? "R" : "L")));
        AcceptIfClear(&s, cand, pos, o.near_m);
      }
      prev[side] = cur;
    }
  }
  // Parked cars in 6 m slots along both kerbs, poles between kerb and facades.
  int ncar = 0, npole = 0;
  for (double x = line.s.front() + 3.0; x < line.s.back() - 3.0; x += 6.0) {
    const Vec3 c = line.At(x), t = line.Tangent(x);
    const Vec3 right = t.cross(up).normalized();
    const Vec3 nrm = right.cross(t).normalized();
    for (int side = 0; side < 2; ++side) {
      if (rng->Uniform() >= o.car_prob) continue;
      const double sgn = side == 0 ? 1.0 : -1.0;
      const double lx = rng->Uniform(3.9, 4.9), ly = rng->Uniform(1.7, 1.9), lz = rng->Uniform(1.35, 1.6);
      Scene cand;
      AddBox(&cand, c - o.camera_height_m * nrm + sgn * (o.car_offset_m + rng->Uniform(-0.2, 0.2)) * right, t, nrm, lx,
             ly, lz, tex(), rng->Uniform(-0.6, 0.3), "car" + std::to_string(ncar), true, false);
      if (AcceptIfClear(&s, cand, pos, o.near_m)) ++ncar;
    }
  }
  for (int side = 0; side < 2; ++side) {
    const double sgn = side == 0 ? 1.0 : -1.0;
    for (double x = line.s.front() + rng->Uniform(0.0, o.pole_spacing_m); x < line.s.back();
         x += o.pole_spacing_m * rng->Uniform(0.6, 1.4)) {
      const Vec3 c = line.At(x), t = line.Tangent(x);
      const Vec3 right = t.cross(up).normalized();
      const Vec3 nrm = right.cross(t).normalized();
      Scene cand;
      AddBox(&cand, c - o.camera_height_m * nrm + sgn * (o.car_offset_m + 1.7) * right, t, up, 0.3, 0.3,
             rng->Uniform(4.0, 7.0), tex(), rng->Uniform(-0.4, 0.2), "pole" + std::to_string(npole), true, false);
      if (AcceptIfClear(&s, cand, pos, o.near_m)) ++npole;
    }
  }
  s.sky_log = 0.0;  // bright, untextured sky
  return s;
}

}  // namespace

Scene BuildScene(SceneKind kind, const std::vector<SE3>& path, const SceneOptions& options, uint64_t seed,
                 int num_textures) {
  CheckOptions(options, "scene");
  TSB_ENSURE(path.size() >= 2, DataError, "scene needs at least 2 path poses, got {}", path.size());
  TSB_ENSURE(num_textures >= 1, ConfigError, "scene needs at least one texture");
  Rng rng(seed);
  Scene s;
  switch (kind) {
    case SceneKind::kRpgBox:
    case SceneKind::kRpgMonitor:
    case SceneKind::kRpgBin:
    case SceneKind::kRpgDesk:
      s = BuildRpg(kind, path, options, &rng, num_textures);
      break;
    case SceneKind::kMvsecRoom:
      s = BuildMvsecRoom(path, options, &rng, num_textures);
      break;
    case SceneKind::kDsecStreet:
      s = BuildDsecStreet(path, options, &rng, num_textures);
      break;
  }
  // Random texture offsets (fractions of the period) for planes outside groups, from their own
  // stream so that they do not change the geometry's random draws.
  Rng offsets(Mix64(seed ^ 0x5ce9e0ffULL));
  for (auto& p : s.planes) {
    const double u = offsets.Uniform(), v = offsets.Uniform();
    if (p.group < 0) {
      p.tex_u0 = u;
      p.tex_v0 = v;
    }
  }
  s.near_m = options.near_m;
  return s;
}

}  // namespace the_sean
