#pragma once
/// \file
/// Stereo (any number of cameras) event simulation on a textured planar scene (ESIM + v2e).
///
/// Per pixel and render interval (t_a, t_b] with log intensities L_a, L_b (ESIM, conventions.md
/// C.1): for every level ref + k C crossed, an event with timestamp linearly interpolated inside
/// the interval, t = t_a + (crossing - L_a) / (L_b - L_a) (t_b - t_a); the reference advances to
/// the crossing. Refractory period, ESIM semantics: an event closer than refractory_us to the
/// pixel's previous emitted event is dropped but the reference still advances.
/// Sensor non-idealities (v2e's taxonomy, conventions.md C.2), all per pixel from counter-based
/// hashes of (noise seed, camera, pixel), so independent of the thread count:
///  - contrast-threshold mismatch, fixed at start: C+/- ~ N(C, sigma), clamped >= contrast_min;
///  - leak ("background activity"): the reference drifts down at leak_hz * C+ per second (jittered
///    per pixel), producing ON events in static regions;
///  - shot noise: Poisson events of random polarity, rate shot_noise_hz per pixel, at uniform
///    times; they do not touch the pixel's reference or refractory state;
///  - hot pixels: a few pixels firing Poisson ON/OFF events at 50-200 Hz;
///  - the reference starts uniformly inside (L - C+, L + C-), i.e. with no crossing pending (a
///    sensor in mid-recording), unless clean.
/// `clean` turns every non-ideality off (ideal ESIM sensor, reference = first render).
///
/// Rendering rate (ESIM adaptive sampling, method 1, lambda = max_motion_px): global steps
/// dt = lambda / F with F the largest image speed of a static point over all tiles, from the
/// camera twist and each tile's inverse depth (image Jacobian at the tile corners times the
/// pixel magnification). With per_tile_schedule, a tile is re-rendered at a step only when
/// waiting one more step would let its own content move more than schedule_margin * lambda px
/// (its inverse depth is raised to a neighbour's when the neighbour's content moves towards it,
/// and to the scene's nearest depth at the image border where the flow points inwards, so that
/// nearer surfaces entering the tile are accounted for), which saves most of the work in slow
/// regions (sky, far facades, around the focus of expansion) while keeping the per-pixel
/// sampling bound.
/// Output: events sorted by (t, pixel index y * width + x, polarity), in chunks covering
/// consecutive time ranges, identical for every thread count.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "the_sean/events/event_types.hpp"
#include "the_sean/events/sim/renderer.hpp"
#include "the_sean/events/sim/scene.hpp"
#include "the_sean/events/sim/spline.hpp"
#include "the_sean/events/sim/texture.hpp"
#include "the_sean/util/config.hpp"

namespace the_sean {

struct SensorOptions {
  static constexpr bool kIsOptions = true;
  bool clean = false;              ///< ideal sensor: no mismatch, refractory, leak, shot noise, hot pixels
  double contrast_pos = 0.2;       ///< nominal ON threshold C+ [log intensity] (v2e default)
  double contrast_neg = 0.2;       ///< nominal OFF threshold C- [log intensity]
  double contrast_sigma = 0.03;    ///< per-pixel threshold mismatch, standard deviation [log intensity]
  double contrast_min = 0.01;      ///< lower clamp of a pixel's threshold
  double refractory_us = 100.0;    ///< refractory period [us]
  double leak_hz = 0.1;            ///< leak (background activity) ON rate per pixel [Hz]
  double leak_jitter = 0.1;        ///< relative standard deviation of the per-pixel leak rate
  double shot_noise_hz = 0.5;      ///< shot-noise rate per pixel [Hz]
  int hot_pixels = 5;              ///< hot pixels per camera
  double hot_pixel_hz_min = 50.0;  ///< hot-pixel rate range [Hz]
  double hot_pixel_hz_max = 200.0;
  bool random_initial_reference = true;  ///< reference uniform in (L - C+, L + C-) at the start

  /// The options actually simulated (all non-idealities off when clean).
  SensorOptions Effective() const;

  template <class V>
  void Visit(V& v) {
    v("clean", clean);
    v("contrast_pos", contrast_pos);
    v("contrast_neg", contrast_neg);
    v("contrast_sigma", contrast_sigma);
    v("contrast_min", contrast_min);
    v("refractory_us", refractory_us);
    v("leak_hz", leak_hz);
    v("leak_jitter", leak_jitter);
    v("shot_noise_hz", shot_noise_hz);
    v("hot_pixels", hot_pixels);
    v("hot_pixel_hz_min", hot_pixel_hz_min);
    v("hot_pixel_hz_max", hot_pixel_hz_max);
    v("random_initial_reference", random_initial_reference);
  }
  void Check(const std::string& path) const;
};

struct RenderOptions {
  static constexpr bool kIsOptions = true;
  double max_motion_px = 0.5;      ///< largest image motion between two renders of a pixel [px] (ESIM lambda)
  double min_interval_us = 5.0;    ///< shortest global render step [us]
  double max_interval_ms = 10.0;   ///< longest global render step, also the longest tile interval [ms]
  int tile_px = 16;                ///< tile size for culling and per-tile scheduling [px]
  bool per_tile_schedule = true;   ///< re-render each tile only as often as its own motion needs
  double schedule_margin = 1.0;    ///< a tile re-renders once its predicted motion exceeds margin * max_motion_px
  double step_fraction = 0.5;      ///< global step = step_fraction * max_motion_px / (largest tile flow); finer
                                   ///< steps let slower tiles render closer to their own bound
  /// Pixels per vector group of the render kernel: 0 = 8 on CPUs with AVX2, else 4; 4 or 8 force
  /// it. Every setting gives byte-identical events (the same IEEE operations per pixel).
  int lanes = 0;

  template <class V>
  void Visit(V& v) {
    v("max_motion_px", max_motion_px);
    v("min_interval_us", min_interval_us);
    v("max_interval_ms", max_interval_ms);
    v("tile_px", tile_px);
    v("per_tile_schedule", per_tile_schedule);
    v("schedule_margin", schedule_margin);
    v("step_fraction", step_fraction);
    v("lanes", lanes);
  }
  void Check(const std::string& path) const;
};

struct CameraSimStats {
  int64_t signal_events = 0;       ///< threshold-crossing events emitted
  int64_t refractory_dropped = 0;  ///< crossings dropped by the refractory period
  int64_t noise_events = 0;        ///< shot-noise and hot-pixel events
  int64_t pixel_renders = 0;       ///< pixels rendered (tiles x pixels over all renders)
  int64_t aliased_renders = 0;     ///< pixel renders with a texel footprint > 0.5 px
  int64_t candidate_tests = 0;     ///< pixel x candidate-plane pairs after tile culling
  double max_texel_px = 0.0;       ///< largest texel footprint seen [px]
  std::vector<int64_t> counts_10ms;  ///< events per 10 ms bin from the start time
};

struct SimStats {
  int64_t steps = 0;               ///< global render steps
  int64_t tile_renders = 0;
  double max_flow_bound_px_s = 0;  ///< largest tile flow bound used for the step size [px/s]
  double wall_s = 0;
  std::vector<CameraSimStats> cameras;
};

class EventSimulator {
 public:
  /// `textures` must outlive the simulator. `z_near_m`: smallest depth a surface can have in view
  /// (used as the inverse-depth bound of tiles at the image border, where unseen geometry enters).
  EventSimulator(Scene scene, const std::vector<Texture>* textures, Se3Spline spline, std::vector<SimCamera> cameras,
                 const SensorOptions& sensor, const RenderOptions& render, double texel_px, double z_near_m,
                 uint64_t noise_seed, int threads);
  ~EventSimulator();
  EventSimulator(const EventSimulator&) = delete;
  EventSimulator& operator=(const EventSimulator&) = delete;

  /// Receives one chunk: per camera the events of the same time range, each sorted.
  using Sink = std::function<void(const std::vector<EventArray>&)>;
  using ProgressFn = std::function<void(int64_t t_ns, const SimStats&)>;
  /// Simulates (t0, t1]; the render at t0 initialises the pixels (no events).
  void Run(int64_t t0_ns, int64_t t1_ns, const Sink& sink, const ProgressFn& progress = {});

  const SimStats& stats() const;
  /// Flow bound [px/s] of every tile of camera `camera` (row-major tiles of render.tile_px) after the
  /// last render step of Run: the bound the schedule uses for the tile's next render.
  std::vector<float> TileFlowBounds(int camera) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace the_sean
