// The eight-lane render kernel passes 32-byte vectors only between always-inline functions inside
// the target("avx2") function RenderTileAvx2, so no call crosses the ABI that -Wpsabi warns about.
#pragma GCC diagnostic ignored "-Wpsabi"
#include "the_sean/events/sim/event_simulator.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>

#include "the_sean/events/sim/huge_page_allocator.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/radix_sort.hpp"
#include "the_sean/util/rng.hpp"
#include "the_sean/util/thread_pool.hpp"
#include "the_sean/util/time.hpp"
#include "the_sean/util/timer.hpp"

namespace the_sean {

SensorOptions SensorOptions::Effective() const {
  if (!clean) return *this;
  SensorOptions o = *this;
  o.contrast_sigma = 0.0;
  o.refractory_us = 0.0;
  o.leak_hz = 0.0;
  o.leak_jitter = 0.0;
  o.shot_noise_hz = 0.0;
  o.hot_pixels = 0;
  o.random_initial_reference = false;
  return o;
}

void SensorOptions::Check(const std::string& path) const {
  TSB_CHECK_GT(path, contrast_pos, 0.0);
  TSB_CHECK_GT(path, contrast_neg, 0.0);
  TSB_CHECK_GE(path, contrast_sigma, 0.0);
  TSB_CHECK_GT(path, contrast_min, 0.0);
  TSB_CHECK_OPTION(contrast_min <= std::min(contrast_pos, contrast_neg), path, contrast_min, "<= contrast_pos and contrast_neg");
  TSB_CHECK_RANGE(path, refractory_us, 0.0, 1e5);
  TSB_CHECK_RANGE(path, leak_hz, 0.0, 1e3);
  TSB_CHECK_RANGE(path, leak_jitter, 0.0, 1.0);
  TSB_CHECK_RANGE(path, shot_noise_hz, 0.0, 1e4);
  TSB_CHECK_RANGE(path, hot_pixels, 0, 100000);
  TSB_CHECK_GE(path, hot_pixel_hz_min, 0.0);
  TSB_CHECK_OPTION(hot_pixel_hz_max >= hot_pixel_hz_min, path, hot_pixel_hz_max, ">= hot_pixel_hz_min");
  TSB_CHECK_LE(path, hot_pixel_hz_max, 1e5);
}

void RenderOptions::Check(const std::string& path) const {
  // ESIM's lambda. At 1e-300 px a 0.05 s demo twin did not finish in 60 s (every render at the
  // minimum step); 0.01 px is 50x finer than the default.
  TSB_CHECK_RANGE(path, max_motion_px, 0.01, 0.5);
  TSB_CHECK_GT(path, min_interval_us, 0.0);
  TSB_CHECK_GT(path, max_interval_ms, 0.0);
  TSB_CHECK_OPTION(max_interval_ms * 1000.0 >= min_interval_us, path, max_interval_ms, ">= min_interval_us");
  TSB_CHECK_RANGE(path, tile_px, 4, 256);
  TSB_CHECK_RANGE(path, schedule_margin, 0.1, 1.0);
  TSB_CHECK_RANGE(path, step_fraction, 0.1, 1.0);
  TSB_CHECK_OPTION(lanes == 0 || lanes == 4 || lanes == 8, path, lanes, "0 (by CPU), 4 or 8");
  TSB_CHECK_OPTION(lanes != 8 || __builtin_cpu_supports("avx2"), path, lanes,
                   "0 or 4 on this CPU (8 needs AVX2)");
}

namespace {

constexpr float kZClip = 1e-3f;
constexpr int kPixBits = 20;  // key = (t - base) << 20 | pixel << 1 | polarity
constexpr int64_t kEpochNs = kNsPerMs;  // noise is generated per absolute millisecond
constexpr int64_t kBinNs = 10 * kNsPerMs;

// Continuous, monotone approximation of log2 (max error ~0.008): exponent + quadratic in the
// mantissa, exact at powers of two.
inline float FastLog2(float x) {
  uint32_t b;
  std::memcpy(&b, &x, 4);
  const float e = static_cast<float>(static_cast<int>(b >> 23) - 127);
  const uint32_t mb = (b & 0x7fffffu) | 0x3f800000u;
  float m;
  std::memcpy(&m, &mb, 4);
  const float f = m - 1.0f;
  return e + f * (1.3465552f - 0.3465552f * f);
}

// FastLog2 of N values (same operations per lane).
template <class F, class I>
__attribute__((always_inline)) inline F FastLog2v(F x) {
  I b;
  std::memcpy(&b, &x, sizeof(b));
  const F e = __builtin_convertvector((b >> 23) - 127, F);
  I mb = (b & 0x7fffff) | 0x3f800000;
  F m;
  std::memcpy(&m, &mb, sizeof(m));
  const F f = m - 1.0f;
  return e + f * (1.3465552f - 0.3465552f * f);
}

inline double Normal01(uint64_t h) {
  const double u1 = std::max(ToUnit(h), 1e-300);
  const double u2 = ToUnit(Mix64(h));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// Poisson count of mean lambda from a uniform hash (inversion; normal approximation for large means).
int64_t PoissonFromHash(double lambda, uint64_t h) {
  if (lambda <= 0.0) return 0;
  if (lambda > 200.0) {
    return std::max<int64_t>(0, std::llround(lambda + std::sqrt(lambda) * Normal01(h)));
  }
  const double u = ToUnit(h);
  double p = std::exp(-lambda), f = p;
  int64_t k = 0;
  while (u > f && k < 10000) {
    ++k;
    p *= lambda / static_cast<double>(k);
    f += p;
  }
  return k;
}

// Key streams of the noise hash (second key).
enum : uint64_t { kKeyCp = 1, kKeyCm, kKeyLeak, kKeyRef, kKeyHot, kKeyShot, kKeyHotEv };

struct PlaneLook {
  const Texture* tex = nullptr;  // null: uniform
  float a = 1.0f, b = 0.0f;      // L = b + a * sample
  float inv_texel = 1.0f, u0 = 0.0f, v0 = 0.0f;
  float lfp = 0.0f;              // log2 of the footprint at which level 0 is used [log2 m]
};

// A visible plane of the current frame in one camera, in texel units (texture coordinates
// u = z (eu' . r) - ou' directly, bounds [ulo, uhi]), with its shading.
struct RenderPlane {
  float nx, ny, nz, d;
  float ux, uy, uz, ou;
  float vx, vy, vz, ov;
  float ulo, uhi, vlo, vhi;
  float zmin;
  float kfp;  // |d| / (footprint at which level 0 is used): lod = log2(kfp * fp / (n . r)^2)
  float a, b;
  const Texture* tex;
};

struct TileState {
  int64_t tau = 0;       // last render
  float fcache = 0.0f;   // flow bound at the last render
  float fnow = 0.0f, fnext = 0.0f;
  float invz = 0.0f;     // max inverse depth at the last render
  float cx[4], cy[4];    // corner rays
  float mx = 0, my = 0;  // centre ray
  float mag = 1.0f;      // max magnification in the tile
  bool render = false;
  // Per-tile statistics (summed in tile order).
  int64_t signal = 0, dropped = 0, pixels = 0, aliased = 0, candidates = 0;
  float min_lod = 1e30f;
};

// Plane bins of 4 x 4 tiles (64 px at 16 px tiles): a street scene has ~1000 planes in view, of
// which a tile's box meets 2-3.
constexpr int kTilesPerBin = 4;

// Arrays of a tile's state block (floats, T^2 each).
enum : int { kSX = 0, kSY, kSFp, kSLeak, kSCp, kSCm, kSLprev, kSRef, kStateArrays };

struct Cam {
  SimCamera cam;
  TileGrid grid;
  int width = 0, height = 0;
  template <typename T>
  using Table = std::vector<T, HugePageAllocator<T>>;
  // Per-pixel state in tile-major order: tile t owns the block of kStateArrays * T^2 floats at
  // t * kStateArrays * T^2 (T = tile side; array a of pixel (x, y) at a * T^2 + (y - y0) * T + (x - x0)),
  // so a tile render reads one contiguous 8 KB block (for T = 16) instead of T rows of each of
  // eight row-major images; partial tiles at the right / bottom border leave their block padded.
  // tlast is tile-major too (T^2 per tile). Values are unaffected (pixel indices in event keys and
  // noise hashes stay row-major, y * width + x).
  Table<float> state;
  Table<int64_t> tlast;
  int tile_side = 0;
  std::size_t tile_px2 = 0;  // T^2
  std::size_t StateIndex(int x, int y) const {  // tile-major position of pixel (x, y) within an array
    const int T = tile_side;
    return static_cast<std::size_t>((y / T) * grid.nx + x / T) * tile_px2 + static_cast<std::size_t>((y % T) * T + x % T);
  }
  float* Block(int t) { return state.data() + static_cast<std::size_t>(t) * kStateArrays * tile_px2; }
  const float* Block(int t) const { return state.data() + static_cast<std::size_t>(t) * kStateArrays * tile_px2; }
  std::vector<TileState> tiles;
  // Per-tile copies for Flows' vector path (index = tile; invz, fcx, fcy in rows padded to nx + 2).
  std::vector<float> soa_invz, soa_fcx, soa_fcy, soa_f, soa_mag, soa_mx, soa_my, soa_cx[4], soa_cy[4];
  std::vector<CameraPlane<float>> planes;
  std::vector<RenderPlane> rplanes;  // parallel to planes
  std::vector<float> plane_boxes;    // bx0, bx1, by0, by1 of each of planes (TileCandidates)
  PlaneBins bins;                    // planes' boxes binned over the tiles (TileCandidates)
  TileMask mask;                     // the tiles rendered this step (CameraPlanes' pre-cull)
  std::vector<float> plane_zmin;     // zmin of each of planes (SortCandidates)
  std::vector<int> hot_pix;
  std::vector<double> hot_rate;
  Vec3 v = Vec3::Zero(), w = Vec3::Zero();  // twist at the step's target time
  // Output buffering: kept (sorted, t > released) and fresh (unsorted).
  std::vector<uint64_t> kept, fresh, merged;
  int64_t next_epoch = 0;
};

}  // namespace

struct EventSimulator::Impl {
  Scene scene;
  const std::vector<Texture>* textures;
  Se3Spline spline;
  SensorOptions sensor;  // effective
  RenderOptions render;
  double texel_px;
  double z_near;
  uint64_t seed;
  ThreadPool pool;
  std::vector<Cam> cams;
  std::vector<PlaneLook> looks;
  std::vector<double> spheres;  // PlaneSpheres(scene)
  SimStats stats;
  int64_t t0 = 0, t1 = 0, base = 0;
  std::vector<std::vector<uint64_t>> tile_out;  // per global tile
  std::vector<std::pair<int, int>> work;        // (camera, tile) to render this step
  std::vector<int> tile_offset;                 // first global tile of each camera

  Impl(int threads) : pool(threads) {}

  void MakeRenderPlanes(Cam* c) const;
  /// Flow bounds of every tile of camera c for its current twist (into fnext or fnow); returns the max.
  float Flows(Cam& c, bool next_slot) const;
  /// Flows with groups of N tiles (every N gives the same values); 8 in FlowsAvx2.
  template <int N>
  __attribute__((always_inline)) inline float FlowsLanes(Cam& c, bool next_slot) const;
  float FlowsAvx2(Cam& c, bool next_slot) const;
  /// Renders tile t of camera ci at t_new (emit: threshold crossings against the previous render),
  /// N = render_lanes pixels per vector group; every N gives the same values.
  void RenderTile(int ci, int t, int64_t t_new, bool emit);
  template <int N>
  __attribute__((always_inline)) inline void RenderTileLanes(int ci, int t, int64_t t_new, bool emit);
  void RenderTileAvx2(int ci, int t, int64_t t_new, bool emit);
  int render_lanes = 4;  ///< 4 (SSE2) or 8 (AVX2 without FMA), from RenderOptions::lanes and the CPU
  /// Prefetches (into L2) the per-pixel state of a tile that is about to be rendered.
  void PrefetchTile(int ci, int t) const;
  void Noise(int ci, int64_t epoch, std::vector<uint64_t>* out) const;
  void Emit(int64_t release, const Sink& sink, bool final);
};

EventSimulator::EventSimulator(Scene scene, const std::vector<Texture>* textures, Se3Spline spline,
                               std::vector<SimCamera> cameras, const SensorOptions& sensor, const RenderOptions& render,
                               double texel_px, double z_near_m, uint64_t noise_seed, int threads)
    : impl_(std::make_unique<Impl>(std::max(1, threads))) {
  CheckOptions(sensor, "events");
  CheckOptions(render, "render");
  TSB_ENSURE(!cameras.empty(), ConfigError, "event simulator needs at least one camera");
  TSB_ENSURE(textures != nullptr, ConfigError, "event simulator needs a texture bank");
  TSB_ENSURE(z_near_m > 0.0, ConfigError, "z_near_m must be > 0, got {}", z_near_m);
  Impl& m = *impl_;
  m.scene = std::move(scene);
  m.textures = textures;
  m.spline = std::move(spline);
  m.sensor = sensor.Effective();
  m.render = render;
  m.render_lanes = render.lanes != 0 ? render.lanes : (__builtin_cpu_supports("avx2") ? 8 : 4);
  m.texel_px = texel_px;
  m.z_near = z_near_m;
  m.seed = noise_seed;
  m.spheres = PlaneSpheres(m.scene);
  // Per-plane appearance.
  for (const auto& p : m.scene.planes) {
    PlaneLook l;
    if (p.texture >= 0) {
      TSB_ENSURE(p.texture < static_cast<int>(textures->size()), ConfigError, "plane {} uses texture {} of {}", p.name,
                 p.texture, textures->size());
      TSB_ENSURE(p.texel_m > 0.0, ConfigError, "plane {} has no texel size (AssignTextureScales)", p.name);
      l.tex = &(*textures)[static_cast<std::size_t>(p.texture)];
      l.a = static_cast<float>(p.contrast);
      l.b = static_cast<float>(p.log_gain + (1.0 - p.contrast) * l.tex->mean_log());
      l.inv_texel = static_cast<float>(1.0 / p.texel_m);
      l.u0 = static_cast<float>(p.tex_u0);
      l.v0 = static_cast<float>(p.tex_v0);
      l.lfp = static_cast<float>(std::log2(p.texel_m / texel_px));
    } else {
      l.b = static_cast<float>(p.log_gain);
    }
    m.looks.push_back(l);
  }
  const SensorOptions& s = m.sensor;
  int offset = 0;
  for (std::size_t ci = 0; ci < cameras.size(); ++ci) {
    Cam c;
    c.cam = std::move(cameras[ci]);
    c.width = c.cam.rays.width;
    c.height = c.cam.rays.height;
    const std::size_t np = static_cast<std::size_t>(c.width) * c.height;
    TSB_ENSURE(np < (1u << (kPixBits - 1)), ConfigError, "sensor of {} pixels exceeds the simulator's limit of {}", np,
               1u << (kPixBits - 1));
    c.grid = TileGrid::Build(c.cam.rays, render.tile_px);
    c.bins.Init(c.grid, kTilesPerBin);
    c.mask.Init(c.grid);
    c.tile_side = render.tile_px;
    c.tile_px2 = static_cast<std::size_t>(render.tile_px) * render.tile_px;
    c.state.assign(c.grid.size() * kStateArrays * c.tile_px2, 0.0f);
    c.tlast.assign(c.grid.size() * c.tile_px2, std::numeric_limits<int64_t>::min() / 2);
    for (int y = 0; y < c.height; ++y) {
      for (int x = 0; x < c.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * c.width + x;
        const std::size_t si = c.StateIndex(x, y);
        float* b = c.state.data() + (si / c.tile_px2) * kStateArrays * c.tile_px2 + si % c.tile_px2;
        auto at = [&](int a) -> float& { return b[static_cast<std::size_t>(a) * c.tile_px2]; };
        at(kSX) = c.cam.rays.xf[i];
        at(kSY) = c.cam.rays.yf[i];
        at(kSFp) = c.cam.rays.fp[i];
        const uint64_t cam_key = ci;
        const double cp = s.contrast_pos + s.contrast_sigma * Normal01(HashKeys(noise_seed, i, kKeyCp, cam_key));
        const double cm = s.contrast_neg + s.contrast_sigma * Normal01(HashKeys(noise_seed, i, kKeyCm, cam_key));
        at(kSCp) = static_cast<float>(std::max(s.contrast_min, cp));
        at(kSCm) = static_cast<float>(std::max(s.contrast_min, cm));
        const double jitter = std::max(0.0, 1.0 + s.leak_jitter * Normal01(HashKeys(noise_seed, i, kKeyLeak, cam_key)));
        at(kSLeak) = static_cast<float>(s.leak_hz * jitter * at(kSCp));
      }
    }
    // Hot pixels: distinct pixels chosen by hash.
    for (int k = 0, tries = 0; k < s.hot_pixels && tries < 100 * (s.hot_pixels + 1); ++tries) {
      const uint64_t h = HashKeys(noise_seed, static_cast<uint64_t>(tries), kKeyHot, ci);
      const int pix = static_cast<int>((h >> 11) % np);
      if (std::find(c.hot_pix.begin(), c.hot_pix.end(), pix) != c.hot_pix.end()) continue;
      c.hot_pix.push_back(pix);
      c.hot_rate.push_back(s.hot_pixel_hz_min + (s.hot_pixel_hz_max - s.hot_pixel_hz_min) * ToUnit(Mix64(h)));
      ++k;
    }
    // Tiles: corner rays, magnification, centre ray.
    const RayTable& r = c.cam.rays;
    c.tiles.resize(c.grid.size());
    for (int t = 0; t < static_cast<int>(c.grid.size()); ++t) {
      TileState& ts = c.tiles[static_cast<std::size_t>(t)];
      const int x0 = c.grid.x_begin(t), x1 = c.grid.x_end(t) - 1, y0 = c.grid.y_begin(t), y1 = c.grid.y_end(t) - 1;
      const int xs[4] = {x0, x1, x0, x1}, ys[4] = {y0, y0, y1, y1};
      for (int k = 0; k < 4; ++k) {
        const std::size_t i = static_cast<std::size_t>(ys[k]) * c.width + xs[k];
        ts.cx[k] = r.xf[i];
        ts.cy[k] = r.yf[i];
      }
      float mg = 0.0f;
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) mg = std::max(mg, r.mag[static_cast<std::size_t>(y) * c.width + x]);
      }
      ts.mag = mg;
      {
        const std::size_t i = static_cast<std::size_t>((y0 + y1) / 2) * c.width + (x0 + x1) / 2;
        ts.mx = r.xf[i];
        ts.my = r.yf[i];
      }
    }
    const std::size_t ntile = c.tiles.size();
    for (auto* v : {&c.soa_f, &c.soa_mag, &c.soa_mx, &c.soa_my}) v->assign(ntile, 0.0f);
    // Flows' padded rows: nx + 2 columns.
    const std::size_t padded = static_cast<std::size_t>(c.grid.nx + 2) * c.grid.ny;
    for (auto* v : {&c.soa_invz, &c.soa_fcx, &c.soa_fcy}) v->assign(padded, 0.0f);
    for (int k = 0; k < 4; ++k) {
      c.soa_cx[k].resize(ntile);
      c.soa_cy[k].resize(ntile);
    }
    for (std::size_t t = 0; t < ntile; ++t) {
      c.soa_mag[t] = c.tiles[t].mag;
      c.soa_mx[t] = c.tiles[t].mx;
      c.soa_my[t] = c.tiles[t].my;
      for (int k = 0; k < 4; ++k) {
        c.soa_cx[k][t] = c.tiles[t].cx[k];
        c.soa_cy[k][t] = c.tiles[t].cy[k];
      }
    }
    m.tile_offset.push_back(offset);
    offset += static_cast<int>(c.grid.size());
    m.cams.push_back(std::move(c));
  }
  m.tile_out.resize(static_cast<std::size_t>(offset));
  m.stats.cameras.resize(m.cams.size());
}

EventSimulator::~EventSimulator() = default;

const SimStats& EventSimulator::stats() const { return impl_->stats; }

std::vector<float> EventSimulator::TileFlowBounds(int camera) const {
  TSB_ENSURE(camera >= 0 && camera < static_cast<int>(impl_->cams.size()), ConfigError,
             "camera {} does not exist (the simulator has {})", camera, impl_->cams.size());
  std::vector<float> f;
  for (const auto& ts : impl_->cams[static_cast<std::size_t>(camera)].tiles) f.push_back(ts.fnow);
  return f;
}

// Flow bounds [px/s] of static points in each tile for the camera twist (c.v, c.w): the image
// Jacobian of a point (x, y, 1/Z) (Chaumette & Hutchinson 2006), evaluated at the tile corners with
// the tile's largest inverse depth, times the largest pixel magnification. Nearer content can
// enter a tile from a neighbour before the tile is rendered again: the neighbour's inverse depth
// counts when its flow points into the tile; beyond the image border, unseen geometry at the
// scene's nearest depth counts when the flow there points inwards.
namespace {
// Image flow of a static point at (x, y) with inverse depth iz for the twist (v, w), for float or
// four lanes (the same expression, so every lane computes exactly what the scalar code computes).
template <typename V>
inline void FlowOf(V x, V y, V iz, const float* vw, V* fx, V* fy) {
  const float vx = vw[0], vy = vw[1], vz = vw[2], wx = vw[3], wy = vw[4], wz = vw[5];
  *fx = (-vx + x * vz) * iz + x * y * wx - (1.0f + x * x) * wy + y * wz;
  *fy = (-vy + y * vz) * iz + (1.0f + y * y) * wx - x * y * wy - x * wz;
}
}  // namespace

float EventSimulator::Impl::Flows(Cam& c, bool next_slot) const {
  return render_lanes == 8 ? FlowsAvx2(c, next_slot) : FlowsLanes<4>(c, next_slot);
}

__attribute__((target("avx2"))) float EventSimulator::Impl::FlowsAvx2(Cam& c, bool next_slot) const {
  return FlowsLanes<8>(c, next_slot);
}

template <int N>
__attribute__((always_inline)) inline float EventSimulator::Impl::FlowsLanes(Cam& c, bool next_slot) const {
  using F = typename Lanes<N>::F;
  using I = typename Lanes<N>::I;
  const float vw[6] = {static_cast<float>(c.v.x()), static_cast<float>(c.v.y()), static_cast<float>(c.v.z()),
                       static_cast<float>(c.w.x()), static_cast<float>(c.w.y()), static_cast<float>(c.w.z())};
  auto flow = [&](float x, float y, float iz, float* fx, float* fy) { FlowOf<float>(x, y, iz, vw, fx, fy); };
  const int nx = c.grid.nx, ny = c.grid.ny;
  const std::size_t nt = c.tiles.size();
  // Structure-of-arrays copies of the inverse depth and the centre flow per tile, rows padded by
  // one column on each side (tile (x, y) at y * (nx + 2) + x + 1; the padding is never selected),
  // so that a group's neighbour columns load as one vector. Four tiles at a time, the same
  // expression per lane as the scalar flow().
  const std::size_t stride = static_cast<std::size_t>(nx) + 2;
  auto pad = [&](int x, int y) { return static_cast<std::size_t>(y) * stride + static_cast<std::size_t>(x + 1); };
  float* siz = c.soa_invz.data();
  float* sfx = c.soa_fcx.data();
  float* sfy = c.soa_fcy.data();
  const float* smx = c.soa_mx.data();
  const float* smy = c.soa_my.data();
  for (int y = 0; y < ny; ++y) {
    const std::size_t t = static_cast<std::size_t>(y) * nx, q = pad(0, y);
    int x = 0;
    for (; x + 4 <= nx; x += 4) {
      const TileState* ts = c.tiles.data() + t + x;
      const v4f iz = {ts[0].invz, ts[1].invz, ts[2].invz, ts[3].invz};
      v4f fx, fy;
      FlowOf<v4f>(LoadN<v4f>(smx + t + x), LoadN<v4f>(smy + t + x), iz, vw, &fx, &fy);
      std::memcpy(siz + q + x, &iz, 16);
      std::memcpy(sfx + q + x, &fx, 16);
      std::memcpy(sfy + q + x, &fy, 16);
    }
    for (; x < nx; ++x) {
      siz[q + x] = c.tiles[t + x].invz;
      flow(smx[t + x], smy[t + x], siz[q + x], &sfx[q + x], &sfy[q + x]);
    }
  }
  const float iz_near = static_cast<float>(1.0 / z_near);
  float* fout = c.soa_f.data();
  // One tile, any position (the reference; rows narrower than a group of N tiles).
  auto one = [&](int tx, int ty) {
    const std::size_t t = static_cast<std::size_t>(ty * nx + tx);
    const TileState& ts = c.tiles[t];
    float iz = siz[pad(tx, ty)];
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int x = tx + dx, y = ty + dy;
        float fx, fy, niz;
        if (x < 0 || y < 0 || x >= nx || y >= ny) {
          niz = iz_near;
          flow(ts.mx, ts.my, niz, &fx, &fy);
        } else {
          const std::size_t nb = pad(x, y);
          niz = siz[nb];
          fx = sfx[nb];
          fy = sfy[nb];
        }
        // Moves towards this tile (direction -dx, -dy), within a 5 degree tolerance.
        const float dot = -(fx * dx + fy * dy);
        if (niz > iz && dot > -0.09f * std::sqrt((fx * fx + fy * fy) * (dx * dx + dy * dy))) iz = niz;
      }
    }
    float best = 0.0f;
    for (int k = 0; k < 4; ++k) {
      const float x = ts.cx[k], y = ts.cy[k];
      float fx, fy, rx, ry;
      flow(x, y, iz, &fx, &fy);
      flow(x, y, 0.0f, &rx, &ry);
      best = std::max(best, std::max(fx * fx + fy * fy, rx * rx + ry * ry));
    }
    fout[t] = 1.05f * ts.mag * std::sqrt(best);
  };
  // N tiles tx .. tx + N - 1 of a row (0 <= tx, tx + N <= nx), lane by lane the same operations in
  // the same order as `one`: a neighbour beyond the image border takes the tile's own centre flow
  // at the scene's nearest depth. Groups may overlap (a tile computed twice gets the same value).
  const F iz_near_n = F{} + iz_near;
  const I iota = Iota<I>();
  auto group = [&](int tx, int ty) __attribute__((always_inline)) {
    const std::size_t t = static_cast<std::size_t>(ty * nx + tx);
    F iz = LoadN<F>(siz + pad(tx, ty));
    // Lanes whose neighbour column tx + j + dx lies in the image, for dx = -1, 0, 1.
    const I col = iota + tx;
    const I in_col[3] = {col >= 1, col >= 0, col < nx - 1};
    F ofx, ofy;  // flow of the own centre at the nearest depth (neighbours beyond the border)
    FlowOf<F>(LoadN<F>(smx + t), LoadN<F>(smy + t), iz_near_n, vw, &ofx, &ofy);
    for (int dy = -1; dy <= 1; ++dy) {
      const int y = ty + dy;
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        F niz = iz_near_n, fx = ofx, fy = ofy;
        if (y >= 0 && y < ny) {
          const std::size_t nb = pad(tx + dx, y);  // lane j: column tx + j + dx (padding at -1 and nx)
          const I in = in_col[dx + 1];
          niz = in ? LoadN<F>(siz + nb) : niz;
          fx = in ? LoadN<F>(sfx + nb) : fx;
          fy = in ? LoadN<F>(sfy + nb) : fy;
        }
        const float fdx = static_cast<float>(dx), fdy = static_cast<float>(dy), fd2 = static_cast<float>(dx * dx + dy * dy);
        const F dot = -(fx * fdx + fy * fdy);
        const I ok = (niz > iz) & (dot > -0.09f * SqrtN<F>((fx * fx + fy * fy) * fd2));
        iz = ok ? niz : iz;
      }
    }
    const F zero = {};
    F best = zero;
    for (int k = 0; k < 4; ++k) {
      const F x = LoadN<F>(c.soa_cx[k].data() + t), y = LoadN<F>(c.soa_cy[k].data() + t);
      F fx, fy, rx, ry;
      FlowOf<F>(x, y, iz, vw, &fx, &fy);
      FlowOf<F>(x, y, zero, vw, &rx, &ry);
      const F a = fx * fx + fy * fy, b = rx * rx + ry * ry;
      const F mx = a < b ? b : a;  // std::max(a, b)
      best = best < mx ? mx : best;
    }
    const F f = 1.05f * LoadN<F>(c.soa_mag.data() + t) * SqrtN<F>(best);
    std::memcpy(fout + t, &f, sizeof(F));
  };
  for (int ty = 0; ty < ny; ++ty) {
    if (nx < N) {
      for (int tx = 0; tx < nx; ++tx) one(tx, ty);
      continue;
    }
    int tx = 0;
    for (; tx + N <= nx; tx += N) group(tx, ty);
    if (tx < nx) group(nx - N, ty);  // overlapping last group
  }
  float fmax = 0.0f;
  for (std::size_t t = 0; t < nt; ++t) {
    const float f = fout[t];
    (next_slot ? c.tiles[t].fnext : c.tiles[t].fnow) = f;
    fmax = std::max(fmax, f);
  }
  return fmax;
}

void EventSimulator::Impl::MakeRenderPlanes(Cam* c) const {
  c->rplanes.resize(c->planes.size());
  CompactBoxes(c->planes, &c->plane_boxes, &c->plane_zmin);
  c->bins.Build(c->plane_boxes.data(), c->planes.size());
  for (std::size_t k = 0; k < c->planes.size(); ++k) {
    const CameraPlane<float>& p = c->planes[k];
    const PlaneLook& l = looks[static_cast<std::size_t>(p.plane)];
    RenderPlane& q = c->rplanes[k];
    const float s = l.tex != nullptr ? l.inv_texel : 1.0f;  // texels per metre
    q.nx = p.nx;
    q.ny = p.ny;
    q.nz = p.nz;
    q.d = p.d;
    q.ux = p.ux * s;
    q.uy = p.uy * s;
    q.uz = p.uz * s;
    q.vx = p.vx * s;
    q.vy = p.vy * s;
    q.vz = p.vz * s;
    const float u0 = l.tex != nullptr ? l.u0 : 0.0f, v0 = l.tex != nullptr ? l.v0 : 0.0f;
    q.ou = p.ou * s - u0;
    q.ov = p.ov * s - v0;
    q.ulo = u0;
    q.uhi = u0 + p.su * s;
    q.vlo = v0;
    q.vhi = v0 + p.sv * s;
    q.zmin = p.zmin;
    q.kfp = std::abs(p.d) * std::exp2(-l.lfp);
    q.a = l.a;
    q.b = l.b;
    q.tex = l.tex;
  }
}

void EventSimulator::Impl::PrefetchTile(int ci, int t) const {
  const Cam& c = cams[static_cast<std::size_t>(ci)];
  const char* b = reinterpret_cast<const char*>(c.Block(t));
  const std::size_t bytes = kStateArrays * c.tile_px2 * sizeof(float);
  for (std::size_t o = 0; o < bytes; o += 64) __builtin_prefetch(b + o, 0, 2);
  const char* tl = reinterpret_cast<const char*>(c.tlast.data() + static_cast<std::size_t>(t) * c.tile_px2);
  for (std::size_t o = 0; o < c.tile_px2 * sizeof(int64_t); o += 64) __builtin_prefetch(tl + o, 0, 2);
}

void EventSimulator::Impl::RenderTile(int ci, int t, int64_t t_new, bool emit) {
  if (render_lanes == 8) {
    RenderTileAvx2(ci, t, t_new, emit);
  } else {
    RenderTileLanes<4>(ci, t, t_new, emit);
  }
}

// The eight-lane kernel: the same code compiled for AVX2 (VEX, 256-bit vectors; FMA is not enabled,
// so no multiply-add is contracted and every lane performs the four-lane build's IEEE operations).
__attribute__((target("avx2"))) void EventSimulator::Impl::RenderTileAvx2(int ci, int t, int64_t t_new, bool emit) {
  RenderTileLanes<8>(ci, t, t_new, emit);
}

template <int N>
__attribute__((always_inline)) inline void EventSimulator::Impl::RenderTileLanes(int ci, int t, int64_t t_new,
                                                                                 bool emit) {
  using F = typename Lanes<N>::F;
  using I = typename Lanes<N>::I;
  Cam& c = cams[static_cast<std::size_t>(ci)];
  TileState& ts = c.tiles[static_cast<std::size_t>(t)];
  std::vector<uint64_t>& out = tile_out[static_cast<std::size_t>(tile_offset[static_cast<std::size_t>(ci)] + t)];
  out.clear();
  thread_local std::vector<int32_t> cand;
  TileCandidates(c.planes, c.plane_boxes.data(), c.bins, c.grid, t, &cand);
  // The planes are in scene order: each tile's candidates nearest first, as NearestHit needs.
  SortCandidates(c.plane_zmin.data(), cand.data(), static_cast<int>(cand.size()));
  const int64_t tau = ts.tau;
  const int64_t span = t_new - tau;
  const double span_d = static_cast<double>(span);
  const float leak_t = static_cast<float>(static_cast<double>(t_new - t0) * 1e-9);
  const int64_t refr = static_cast<int64_t>(std::llround(sensor.refractory_us * 1e3));
  const float sky = static_cast<float>(scene.sky_log);
  const float alias_lod = static_cast<float>(std::log2(texel_px / 0.5));
  const bool random_ref = sensor.random_initial_reference;
  float min_lod = ts.min_lod;
  int64_t signal = 0, dropped = 0, aliased = 0;
  ts.candidates += static_cast<int64_t>(cand.size()) * (c.grid.x_end(t) - c.grid.x_begin(t)) * (c.grid.y_end(t) - c.grid.y_begin(t));
  const RenderPlane* rp = c.rplanes.data();
  const int ncand = static_cast<int>(cand.size());
  const int32_t* cd = cand.data();
  // Tile-major state: local index (y - yb) * T + (x - xb) within each array of the tile's block.
  const std::size_t T = static_cast<std::size_t>(c.tile_side), T2 = c.tile_px2;
  float* blk = c.Block(t);
  const float* rxs = blk + kSX * T2;
  const float* rys = blk + kSY * T2;
  const float* fps = blk + kSFp * T2;
  const float* leak = blk + kSLeak * T2;
  const float* cps = blk + kSCp * T2;
  const float* cms = blk + kSCm * T2;
  float* lprev = blk + kSLprev * T2;
  float* refs = blk + kSRef * T2;
  int64_t* tlast = c.tlast.data() + static_cast<std::size_t>(t) * T2;
  const int xb = c.grid.x_begin(t), xe = c.grid.x_end(t), yb = c.grid.y_begin(t), ye = c.grid.y_end(t);
  const int tw = xe - xb;
  // Log intensity of every pixel (nearest hit, texture), N pixels of a row at a time, in two
  // sweeps over the tile: (a) ray casting, shading constants and mip level per group of N,
  // prefetching the texels it will read; (b) texture sampling (by then mostly from cache) and the
  // threshold crossings against the previous render. Every lane computes exactly what the scalar
  // ray cast and Texture::Sample compute.
  const F zclip = F{} + kZClip;
  const F big = F{} + 1e30f;
  const I iota = Iota<I>();
  F zmin4 = big, lod_min4 = F{} + min_lod;
  I alias4 = {};
  // Explicit alignment: outside AVX2 code GCC aligns a 32-byte vector type to 16 bytes only, so the
  // vector storage (allocated by default-target code) would not meet the AVX2 kernel's aligned moves.
  struct alignas(sizeof(F)) Group {
    F bu, bv, lod, pa, pb, lk;
    const Texture* tex[N];
    I tl;
    std::size_t li, pix;  // lane 0: local index in the tile's state arrays, pixel index (y * width + x)
    int nl;
    bool same, textured, any_tex;
  };
  thread_local std::vector<Group> groups;
  groups.resize(static_cast<std::size_t>((tw + N - 1) / N) * (ye - yb));
  std::size_t ng = 0;
  for (int y = yb; y < ye; ++y) {
    const std::size_t row = static_cast<std::size_t>(y - yb) * T - static_cast<std::size_t>(xb);  // + x: local index
    const std::size_t prow = static_cast<std::size_t>(y) * c.width;                               // + x: pixel index
    for (int x = xb; x < xe; x += N) {
      Group& g = groups[ng++];
      const int nl = std::min(N, xe - x);
      F rx, ry, fp4, lk;
      if (nl == N) {
        std::memcpy(&rx, rxs + row + x, sizeof(F));
        std::memcpy(&ry, rys + row + x, sizeof(F));
        std::memcpy(&fp4, fps + row + x, sizeof(F));
        std::memcpy(&lk, leak + row + x, sizeof(F));
      } else {
        for (int j = 0; j < N; ++j) {  // lanes past the tile repeat its last pixel
          const std::size_t i = row + x + std::min(j, nl - 1);
          rx[j] = rxs[i];
          ry[j] = rys[i];
          fp4[j] = fps[i];
          lk[j] = leak[i];
        }
      }
      F bz = big, bu = {}, bv = bu, bd = bu;
      I sel = I{} - 1;
      for (int k = 0; k < ncand; ++k) {
        const RenderPlane& p = rp[cd[k]];
        // Nearest first: once every lane has a hit nearer than this plane can be, stop (a plane
        // tested beyond that point cannot change any lane: z >= zmin >= bz fails z < bz).
        // p.zmin >= max_j bz[j] (every bz is finite: 1e30 or a selected z < 1e30).
        if (AllLanes((F{} + p.zmin) >= bz)) break;
        const F den = p.nx * rx + p.ny * ry + p.nz;
        const F z = p.d / den;
        const F u = z * (p.ux * rx + p.uy * ry + p.uz) - p.ou;
        const F v = z * (p.vx * rx + p.vy * ry + p.vz) - p.ov;
        const I ok = (z > zclip) & (z < bz) & (u >= p.ulo) & (u <= p.uhi) & (v >= p.vlo) & (v <= p.vhi);
        bz = ok ? z : bz;
        bu = ok ? u : bu;
        bv = ok ? v : bv;
        bd = ok ? den : bd;
        sel = ok ? I{} + cd[k] : sel;
      }
      // Shading: plane constants per lane.
      const I hit = sel >= 0;
      F pa, pb, kfp;
      bool same = true, textured = true, any_tex = false;
      I tl;  // lanes on a textured plane
      const bool one_plane = sel[0] >= 0 && AllLanes(sel == (I{} + sel[0]));
      if (one_plane) {
        const RenderPlane& p = rp[sel[0]];
        pa = F{} + p.a;
        pb = F{} + p.b;
        kfp = F{} + p.kfp;
        g.tex[0] = p.tex;  // the only one read for a group on one plane (same)
        textured = any_tex = p.tex != nullptr;
        tl = I{} + (textured ? -1 : 0);
      } else {
        // Lanes on several planes (or the sky): the constants by lane selects, one distinct plane
        // at a time (vector blends, not lane stores that a vector load would then wait for).
        pa = F{};
        pb = F{} + sky;
        kfp = F{} + 1.0f;
        tl = I{};
        I todo = hit;
        while (AnyLane(todo)) {
          int j = 0;
          while (todo[j] == 0) ++j;
          const RenderPlane& p = rp[sel[j]];
          const I m = sel == (I{} + sel[j]);
          pa = m ? F{} + p.a : pa;
          pb = m ? F{} + p.b : pb;
          kfp = m ? F{} + p.kfp : kfp;
          if (p.tex != nullptr) tl |= m;
          todo &= ~m;
        }
        for (int j = 0; j < N; ++j) {
          g.tex[j] = sel[j] >= 0 ? rp[sel[j]].tex : nullptr;
          same = same && g.tex[j] == g.tex[0];
          textured = textured && g.tex[j] != nullptr;
          any_tex = any_tex || g.tex[j] != nullptr;
        }
      }
      const I lane_ok = iota < nl;
      zmin4 = (hit & lane_ok) ? (bz < zmin4 ? bz : zmin4) : zmin4;
      g.pa = pa;
      g.pb = pb;
      g.lk = lk;
      g.tl = tl;
      g.li = row + static_cast<std::size_t>(x);
      g.pix = prow + static_cast<std::size_t>(x);
      g.nl = nl;
      g.same = same;
      g.textured = textured;
      g.any_tex = any_tex;
      if (any_tex) {
        const F lod = FastLog2v<F, I>(kfp * fp4 / (bd * bd));
        const I counted = tl & lane_ok;
        lod_min4 = counted ? (lod < lod_min4 ? lod : lod_min4) : lod_min4;
        alias4 -= counted & (lod < alias_lod);
        g.bu = bu;
        g.bv = bv;
        g.lod = lod;
        if (same && textured) {
          g.tex[0]->template PrefetchN<N>(bu, bv, lod);
        } else {
          for (int j = 0; j < N; ++j) {
            if (g.tex[j] != nullptr) g.tex[j]->Prefetch(bu[j], bv[j], lod[j]);
          }
        }
      }
    }
  }
  // Threshold crossings (ESIM) of pixel i (local index; pix: pixel index) from the previous render's
  // log intensity lp to ln, at times interpolated linearly inside (tau, t_new].
  auto crossings = [&](std::size_t i, std::size_t pix, float ln, float lp) {
    float ref = refs[i];
    const float cp = cps[i], cm = cms[i];
    if (!(ln >= ref + cp || ln <= ref - cm)) return;
    const float dl = ln - lp;
    const float inv = dl != 0.0f ? 1.0f / dl : 0.0f;
    const bool on = ln >= ref + cp;
    const float step = on ? cp : -cm;
    const uint64_t pix_key = (static_cast<uint64_t>(pix) << 1) | (on ? 1u : 0u);
    int64_t tl = tlast[i];
    for (;;) {
      const float cross = ref + step;
      if (on ? !(ln >= cross) : !(ln <= cross)) break;
      ref = cross;
      double frac = dl != 0.0f ? static_cast<double>((cross - lp) * inv) : 1.0;
      frac = std::clamp(frac, 0.0, 1.0);
      int64_t te = tau + static_cast<int64_t>(frac * span_d + 0.5);
      te = std::clamp(te, tau + 1, t_new);
      if (te - tl >= refr) {
        out.push_back((static_cast<uint64_t>(te - base) << kPixBits) | pix_key);
        tl = te;
        ++signal;
      } else {
        ++dropped;
      }
    }
    tlast[i] = tl;
    refs[i] = ref;
  };
  for (std::size_t gi = 0; gi < ng; ++gi) {
    const Group& g = groups[gi];
    F L = g.pb;
    if (g.any_tex) {
      F sample;
      if (g.same && g.textured) {
        sample = g.tex[0]->template SampleN<N>(g.bu, g.bv, g.lod);
      } else {
        for (int j = 0; j < N; ++j) sample[j] = g.tex[j] != nullptr ? g.tex[j]->Sample(g.bu[j], g.bv[j], g.lod[j]) : 0.0f;
      }
      L = g.tl ? g.pb + g.pa * sample : g.pb;
    }
    const F ln = L + g.lk * leak_t;
    // Pass 2 on the group right away: crossings against the previous render (in the same row-major
    // order as a separate pass over the tile), the new log intensity becoming the previous one.
    const std::size_t i = g.li;
    if (!emit) {
      for (int j = 0; j < g.nl; ++j) {
        lprev[i + j] = ln[j];
        if (random_ref) {
          const double u = ToUnit(HashKeys(seed, g.pix + j, kKeyRef, static_cast<uint64_t>(ci)));
          refs[i + j] = static_cast<float>(ln[j] - cps[i + j] + (cps[i + j] + cms[i + j]) * u);  // no pending crossing: L - C+ < ref < L + C-
        } else {
          refs[i + j] = ln[j];
        }
      }
    } else if (g.nl == N) {  // N pixels: most cross no threshold
      F lp, ref, cp, cm;
      std::memcpy(&lp, lprev + i, sizeof(F));
      std::memcpy(&ref, refs + i, sizeof(F));
      std::memcpy(&cp, cps + i, sizeof(F));
      std::memcpy(&cm, cms + i, sizeof(F));
      std::memcpy(lprev + i, &ln, sizeof(F));
      const I fire = (ln >= ref + cp) | (ln <= ref - cm);
      if (AnyLane(fire)) {
        for (int j = 0; j < N; ++j) {
          if (fire[j]) crossings(i + j, g.pix + j, ln[j], lp[j]);
        }
      }
    } else {
      for (int j = 0; j < g.nl; ++j) {
        const float lp = lprev[i + j];
        lprev[i + j] = ln[j];
        crossings(i + j, g.pix + j, ln[j], lp);
      }
    }
  }
  float zmin = zmin4[0];
  min_lod = lod_min4[0];
  for (int j = 1; j < N; ++j) {
    zmin = std::min(zmin, zmin4[j]);
    min_lod = std::min(min_lod, lod_min4[j]);
  }
  for (int j = 0; j < N; ++j) aliased += alias4[j];
  const float invz = zmin < 1e29f ? 1.0f / zmin : 0.0f;
  ts.invz = invz;
  ts.tau = t_new;
  ts.min_lod = min_lod;
  ts.signal += signal;
  ts.dropped += dropped;
  ts.aliased += aliased;
  ts.pixels += static_cast<int64_t>(xe - xb) * (ye - yb);
}

// Shot-noise and hot-pixel events of camera ci in the absolute millisecond `epoch`, restricted to
// (t0, t1]; a function of (seed, camera, epoch) only.
void EventSimulator::Impl::Noise(int ci, int64_t epoch, std::vector<uint64_t>* out) const {
  const Cam& c = cams[static_cast<std::size_t>(ci)];
  const int64_t e0 = epoch * kEpochNs;
  const uint64_t np = static_cast<uint64_t>(c.width) * c.height;
  const uint64_t ekey = static_cast<uint64_t>(epoch);
  auto push = [&](int64_t t, uint64_t pix, bool on) {
    if (t <= t0 || t > t1) return;
    out->push_back((static_cast<uint64_t>(t - base) << kPixBits) | (pix << 1) | (on ? 1u : 0u));
  };
  if (sensor.shot_noise_hz > 0.0) {
    const uint64_t stream = (static_cast<uint64_t>(ci) << 8) | kKeyShot;
    const int64_t n = PoissonFromHash(sensor.shot_noise_hz * static_cast<double>(np) * 1e-9 * kEpochNs,
                                      HashKeys(seed, ekey, stream, ~0ULL));
    for (int64_t k = 0; k < n; ++k) {
      const uint64_t h = HashKeys(seed, ekey, stream, static_cast<uint64_t>(k));
      const uint64_t pix = static_cast<uint64_t>((static_cast<unsigned __int128>(h) * np) >> 64);
      const uint64_t h2 = Mix64(h);
      const int64_t t = e0 + static_cast<int64_t>((h2 >> 11) % static_cast<uint64_t>(kEpochNs));
      push(t, pix, (h2 & 1u) != 0);
    }
  }
  for (std::size_t j = 0; j < c.hot_pix.size(); ++j) {
    const uint64_t stream = (static_cast<uint64_t>(ci) << 8) | kKeyHotEv;
    const uint64_t hk = HashKeys(seed, ekey, stream, j << 20);
    const int64_t n = PoissonFromHash(c.hot_rate[j] * 1e-9 * kEpochNs, hk);
    for (int64_t k = 0; k < n; ++k) {
      const uint64_t h = Mix64(hk + static_cast<uint64_t>(k) + 1);
      push(e0 + static_cast<int64_t>((h >> 11) % static_cast<uint64_t>(kEpochNs)), static_cast<uint64_t>(c.hot_pix[j]),
           (h & 1u) != 0);
    }
  }
}

void EventSimulator::Impl::Emit(int64_t release, const Sink& sink, bool final) {
  std::vector<EventArray> chunk(cams.size());
  const uint64_t limit = final ? std::numeric_limits<uint64_t>::max()
                               : (static_cast<uint64_t>(release - base + 1) << kPixBits);
  for (std::size_t ci = 0; ci < cams.size(); ++ci) {
    Cam& c = cams[ci];
    // Noise of every epoch that starts by the release time (its later events stay pending).
    const int64_t last_epoch = (final ? t1 : release) / kEpochNs;
    for (; c.next_epoch <= last_epoch; ++c.next_epoch) Noise(static_cast<int>(ci), c.next_epoch, &c.fresh);
    RadixSortKeys(&c.fresh, &c.merged);  // merged: scratch here, rebuilt below
    c.merged.clear();
    c.merged.reserve(c.kept.size() + c.fresh.size());
    std::merge(c.kept.begin(), c.kept.end(), c.fresh.begin(), c.fresh.end(), std::back_inserter(c.merged));
    c.fresh.clear();
    const std::size_t n = static_cast<std::size_t>(std::lower_bound(c.merged.begin(), c.merged.end(), limit) - c.merged.begin());
    EventArray& ea = chunk[ci];
    ea.reserve(n);
    CameraSimStats& cs = stats.cameras[ci];
    for (std::size_t k = 0; k < n; ++k) {
      const uint64_t key = c.merged[k];
      const int64_t t = static_cast<int64_t>(key >> kPixBits) + base;
      const uint32_t pix = static_cast<uint32_t>((key & ((1u << kPixBits) - 1)) >> 1);
      ea.push_back(static_cast<uint16_t>(pix % static_cast<uint32_t>(c.width)),
                   static_cast<uint16_t>(pix / static_cast<uint32_t>(c.width)), t, static_cast<uint8_t>(key & 1u));
      const std::size_t bin = static_cast<std::size_t>((t - t0 - 1) / kBinNs);
      if (cs.counts_10ms.size() <= bin) cs.counts_10ms.resize(bin + 1, 0);
      ++cs.counts_10ms[bin];
    }
    c.kept.assign(c.merged.begin() + static_cast<std::ptrdiff_t>(n), c.merged.end());
  }
  bool any = false;
  for (const auto& e : chunk) any = any || !e.empty();
  if (any) sink(chunk);
}

void EventSimulator::Run(int64_t t0_ns, int64_t t1_ns, const Sink& sink, const ProgressFn& progress) {
  Impl& m = *impl_;
  TSB_ENSURE(t0_ns >= 0, ConfigError, "simulation times must be >= 0, got {}", t0_ns);
  TSB_ENSURE(t1_ns > t0_ns, ConfigError, "simulation interval is empty: [{}, {}]", FormatStampSec(t0_ns),
             FormatStampSec(t1_ns));
  TSB_ENSURE(t0_ns >= m.spline.t_begin_ns() && t1_ns <= m.spline.t_end_ns(), DataError,
             "simulation interval [{}, {}] is outside the trajectory [{}, {}]", FormatStampSec(t0_ns),
             FormatStampSec(t1_ns), FormatStampSec(m.spline.t_begin_ns()), FormatStampSec(m.spline.t_end_ns()));
  const int64_t wall0 = WallNs();
  m.t0 = t0_ns;
  m.t1 = t1_ns;
  m.base = t0_ns - 1;
  m.stats = SimStats();
  m.stats.cameras.resize(m.cams.size());
  for (auto& c : m.cams) {
    c.next_epoch = (t0_ns + 1) / kEpochNs;  // first epoch that can hold a time > t0
    c.kept.clear();
    c.fresh.clear();
    std::fill(c.tlast.begin(), c.tlast.end(), std::numeric_limits<int64_t>::min() / 2);
    for (auto& ts : c.tiles) {
      ts.fcache = ts.fnow = ts.fnext = ts.invz = 0.0f;
      ts.signal = ts.dropped = ts.pixels = ts.aliased = ts.candidates = 0;
      ts.min_lod = 1e30f;
    }
  }
  const double lambda = m.render.max_motion_px;
  const int64_t dt_min = std::max<int64_t>(1, std::llround(m.render.min_interval_us * 1e3));
  const int64_t dt_max = std::max<int64_t>(dt_min, std::llround(m.render.max_interval_ms * 1e6));
  const double margin = m.render.per_tile_schedule ? m.render.schedule_margin : 1.0;
  const double step_fraction = m.render.per_tile_schedule ? m.render.step_fraction : 1.0;

  // planes: also the planes in view, for every tile or (only_rendered) for the tiles with
  // TileState::render (CameraPlanes' pre-cull; the candidate lists of those tiles are unchanged).
  auto set_pose = [&](int64_t t, bool planes, bool only_rendered = false) {
    const SplineState st = m.spline.Evaluate(t);
    for (auto& c : m.cams) CameraTwist(st, c.cam.T_left_cam, &c.v, &c.w);
    if (!planes) return;
    m.pool.ParallelFor(m.cams.size(), [&](std::size_t ci) {
      Cam& c = m.cams[ci];
      const RayTable& r = c.cam.rays;
      if (only_rendered) c.mask.Mark(static_cast<int>(c.tiles.size()), [&](int k) { return c.tiles[static_cast<std::size_t>(k)].render; });
      CameraPlanes<float>(m.scene, st.T_world_body * c.cam.T_left_cam, kZClip, r.x_min, r.x_max, r.y_min, r.y_max,
                          &c.planes, &m.spheres, PlaneOrder::kScene, only_rendered ? &c.mask : nullptr);
      m.MakeRenderPlanes(&c);
    });
  };
  std::atomic<std::size_t> next{0};
  auto render_work = [&](int64_t t_new, bool emit) {
    next = 0;
    const std::size_t n = m.work.size();
    const int nt = std::min<int>(m.pool.num_threads(), static_cast<int>(std::max<std::size_t>(1, n)));
    m.pool.ParallelForRange(static_cast<std::size_t>(nt), [&](std::size_t, std::size_t, int) {
      bool first = true;
      for (std::size_t k = next++; k < n; k = next++) {
        // Per-pixel state of the tiles this thread likely renders next (a hint only).
        if (first && k + 1 < n) m.PrefetchTile(m.work[k + 1].first, m.work[k + 1].second);
        if (k + 2 < n) m.PrefetchTile(m.work[k + 2].first, m.work[k + 2].second);
        first = false;
        m.RenderTile(m.work[k].first, m.work[k].second, t_new, emit);
      }
    });
    m.stats.tile_renders += static_cast<int64_t>(n);
  };
  std::vector<float> cam_fmax(m.cams.size());
  auto flows = [&](bool next_slot) {
    m.pool.ParallelFor(m.cams.size(), [&](std::size_t ci) { cam_fmax[ci] = m.Flows(m.cams[ci], next_slot); });
    float fmax = 0.0f;
    for (float f : cam_fmax) fmax = std::max(fmax, f);
    return fmax;
  };

  // Initial render (no events).
  set_pose(t0_ns, true);
  m.work.clear();
  for (int ci = 0; ci < static_cast<int>(m.cams.size()); ++ci) {
    for (int t = 0; t < static_cast<int>(m.cams[static_cast<std::size_t>(ci)].tiles.size()); ++t) m.work.emplace_back(ci, t);
  }
  for (auto& c : m.cams) {
    for (auto& ts : c.tiles) ts.tau = t0_ns;
  }
  render_work(t0_ns, false);
  for (auto& c : m.cams) {
    for (auto& ts : c.tiles) ts.min_lod = 1e30f, ts.aliased = 0, ts.pixels = 0, ts.candidates = 0;
  }
  float fnow_max = flows(false);
  for (auto& c : m.cams) {
    for (auto& ts : c.tiles) ts.fcache = ts.fnow;
  }
  int64_t t = t0_ns, last_emit = t0_ns;
  int64_t step_no = 0;
  while (t < t1_ns) {
    // Step size from the flow now and at the candidate next time (one refinement).
    auto step_for = [&](float f) {
      const double dt = f > 0.0f ? step_fraction * lambda / f * 1e9 : static_cast<double>(dt_max);
      return std::clamp<int64_t>(static_cast<int64_t>(dt), dt_min, dt_max);
    };
    int64_t dt = step_for(fnow_max);
    int64_t t_next = std::min(t1_ns, t + dt);
    set_pose(t_next, false);
    float fnext_max = flows(true);
    const int64_t dt2 = step_for(std::max(fnow_max, fnext_max));
    if (dt2 < dt && t_next < t1_ns) {
      dt = dt2;
      t_next = std::min(t1_ns, t + dt);
      set_pose(t_next, false);
      fnext_max = flows(true);
    }
    m.stats.max_flow_bound_px_s = std::max(m.stats.max_flow_bound_px_s, static_cast<double>(std::max(fnow_max, fnext_max)));
    const int64_t t_after = t_next + dt;
    const bool last = t_next >= t1_ns;
    m.work.clear();
    for (int ci = 0; ci < static_cast<int>(m.cams.size()); ++ci) {
      Cam& c = m.cams[static_cast<std::size_t>(ci)];
      for (int k = 0; k < static_cast<int>(c.tiles.size()); ++k) {
        TileState& ts = c.tiles[static_cast<std::size_t>(k)];
        bool r = last || !m.render.per_tile_schedule;
        if (!r) {
          const int64_t wait = t_after - ts.tau;
          const double f = std::max({ts.fcache, ts.fnow, ts.fnext});
          r = wait > dt_max || static_cast<double>(wait) * 1e-9 * f > margin * lambda;
        }
        ts.render = r;
        if (r) m.work.emplace_back(ci, k);
      }
    }
    if (!m.work.empty()) {
      set_pose(t_next, true, true);
      render_work(t_next, true);
    }
    // Rendered tiles: new depth, so refresh the flow bounds (the neighbours' too).
    fnow_max = flows(false);
    for (auto& c : m.cams) {
      for (auto& ts : c.tiles) {
        if (ts.render) ts.fcache = ts.fnow;
      }
    }
    // Gather new events (tile order) and release what every tile has passed.
    int64_t release = t_next;
    for (std::size_t ci = 0; ci < m.cams.size(); ++ci) {
      Cam& c = m.cams[ci];
      for (std::size_t k = 0; k < c.tiles.size(); ++k) {
        release = std::min(release, c.tiles[k].tau);
        if (!c.tiles[k].render) continue;
        const auto& buf = m.tile_out[static_cast<std::size_t>(m.tile_offset[ci]) + k];
        c.fresh.insert(c.fresh.end(), buf.begin(), buf.end());
      }
    }
    t = t_next;
    ++step_no;
    if (last || release - last_emit >= 2 * kNsPerMs) {
      m.Emit(release, sink, last);
      last_emit = release;
      if (progress) {
        m.stats.steps = step_no;
        m.stats.wall_s = static_cast<double>(WallNs() - wall0) * 1e-9;
        progress(t, m.stats);
      }
    }
  }
  m.stats.steps = step_no;
  for (std::size_t ci = 0; ci < m.cams.size(); ++ci) {
    CameraSimStats& cs = m.stats.cameras[ci];
    float min_lod = 1e30f;
    for (const auto& ts : m.cams[ci].tiles) {
      cs.signal_events += ts.signal;
      cs.refractory_dropped += ts.dropped;
      cs.pixel_renders += ts.pixels;
      cs.aliased_renders += ts.aliased;
      cs.candidate_tests += ts.candidates;
      min_lod = std::min(min_lod, ts.min_lod);
    }
    cs.max_texel_px = min_lod < 1e29f ? m.texel_px * std::exp2(std::max(0.0f, -min_lod)) : 0.0;
    int64_t total = 0;
    for (int64_t v : cs.counts_10ms) total += v;
    cs.noise_events = total - cs.signal_events;
  }
  m.stats.wall_s = static_cast<double>(WallNs() - wall0) * 1e-9;
}

}  // namespace the_sean
