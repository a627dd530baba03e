// tsb_events_tool: test/measurement helper for the dataset I/O (not installed).
//   tsb_events_tool write-dsec DIR EVENTS_PER_CAMERA [--uncompressed] [--rate EV_PER_S]
//       streams a synthetic DSEC sequence (real zurich_city_04_a calibration) in 10 ms slices.
//   tsb_events_tool read SEQ [--no-rectify]
//       OpenSequence + reads every event in 10 ms windows; prints counts, a checksum, wall time
//       and peak RSS.
// Errors: one line on stderr, exit 1 (as the_sean_bench).

#include <fmt/format.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "synthetic_stream.hpp"
#include "the_sean/events/sequence.hpp"
#include "the_sean/events/writers.hpp"
#include "the_sean/geometry/calibration_io.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/time.hpp"
#include "the_sean/util/timer.hpp"

namespace {

using namespace the_sean;

void Truncate(EventArray* e, std::size_t n) {
  if (e->size() <= n) return;
  e->x.resize(n);
  e->y.resize(n);
  e->t_ns.resize(n);
  e->p.resize(n);
}

int WriteDsec(int argc, char** argv) {
  TSB_ENSURE(argc >= 4, UsageError, "usage: write-dsec DIR EVENTS_PER_CAMERA [--uncompressed] [--rate EV_PER_S]");
  const std::string dir = argv[2];
  const int64_t total = std::stoll(argv[3]);
  DsecWriteOptions o;
  double rate = 2e6;
  for (int i = 4; i < argc; ++i) {
    if (std::strcmp(argv[i], "--uncompressed") == 0) {
      o.compress = false;
    } else if (std::strcmp(argv[i], "--rate") == 0 && i + 1 < argc) {
      rate = std::stod(argv[++i]);
    } else {
      TSB_THROW(UsageError, "unknown argument '{}'", argv[i]);
    }
  }
  const StereoRig rig = LoadDsecCamToCam(std::string(TSB_SHARED_DATA_DIR) + "/calib/dsec/zurich_city_04_a/cam_to_cam.yaml");
  o.t_offset_us = 36470LL * 1000000;
  auto w = MakeDsecWriter(dir, rig, o);
  testing::SyntheticStream gen(rig.left.width, rig.left.height, rate, o.t_offset_us * 1000, 42);
  int64_t written = 0;
  const int64_t t0 = WallNs();
  while (written < total) {
    StereoEvents ev = gen.Next(10 * kNsPerMs);
    const std::size_t keep = static_cast<std::size_t>(std::min<int64_t>(total - written, ev.left.size()));
    Truncate(&ev.left, keep);
    Truncate(&ev.right, keep);
    w->Append(ev);
    written += static_cast<int64_t>(keep);
  }
  w->Close();
  std::printf("wrote %lld events per camera to %s in %.2f s (peak RSS %.1f MB)\n", static_cast<long long>(written),
              dir.c_str(), NsToSec(WallNs() - t0), PeakRssMb());
  return 0;
}

int Read(int argc, char** argv) {
  TSB_ENSURE(argc >= 3, UsageError, "usage: read SEQ [--no-rectify]");
  OpenOptions o;
  for (int i = 3; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no-rectify") == 0) {
      o.rectify = false;
    } else {
      TSB_THROW(UsageError, "unknown argument '{}'", argv[i]);
    }
  }
  const int64_t t0 = WallNs();
  const Sequence seq = OpenSequence(argv[2], o);
  auto src = seq.OpenEvents();
  int64_t n_left = 0, n_right = 0;
  uint64_t checksum = 0;
  double rect_sum = 0.0;
  int64_t t = std::min(src->left_info().t_begin_ns, src->right_info().t_begin_ns);
  StereoEvents ev;
  for (;;) {
    t += 10 * kNsPerMs;
    ev.clear();
    if (!src->ReadUntil(t, &ev)) break;
    for (const EventArray* e : {&ev.left, &ev.right}) {
      for (std::size_t i = 0; i < e->size(); ++i) {
        checksum = checksum * 31 + (static_cast<uint64_t>(e->x[i]) << 40) + (static_cast<uint64_t>(e->y[i]) << 20) +
                   static_cast<uint64_t>(e->t_ns[i]) + e->p[i];
        if (e->rectified() && e->xr[i] == e->xr[i]) rect_sum += e->xr[i];
      }
    }
    n_left += static_cast<int64_t>(ev.left.size());
    n_right += static_cast<int64_t>(ev.right.size());
  }
  const double wall = NsToSec(WallNs() - t0);
  std::printf("left %lld right %lld checksum %016llx rect_sum %.6g wall_s %.3f events_per_s %.4g peak_rss_mb %.1f\n",
              static_cast<long long>(n_left), static_cast<long long>(n_right), static_cast<unsigned long long>(checksum),
              rect_sum, wall, static_cast<double>(n_left + n_right) / wall, PeakRssMb());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc >= 2 && std::strcmp(argv[1], "write-dsec") == 0) return WriteDsec(argc, argv);
    if (argc >= 2 && std::strcmp(argv[1], "read") == 0) return Read(argc, argv);
    std::fprintf(stderr, "usage: tsb_events_tool write-dsec DIR N [--uncompressed] [--rate R] | read SEQ [--no-rectify]\n");
    return 2;
  } catch (const the_sean::UsageError& e) {
    std::fprintf(stderr, "tsb_events_tool: error: %s\n", e.what());
    return 2;
  } catch (const the_sean::Error& e) {
    std::fprintf(stderr, "tsb_events_tool: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsb_events_tool: error: unexpected exception: %s\n", e.what());
    return 3;
  }
}
