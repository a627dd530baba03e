// the_sean_bench info: summary of a recording (format, resolution, per-camera event counts, time
// span, mean/peak event rate over 10 ms bins, calibration, ground-truth span). Reads and validates
// every event once; data errors exit 1 with one line (mapped in main).

#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "the_sean/events/sequence.hpp"
#include "the_sean/events/sequence_stats.hpp"
#include "the_sean/geometry/trajectory.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean::apps {

namespace {

std::string JsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      o += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
    } else {
      o += c;
    }
  }
  return o + "\"";
}

std::string JsonStream(const StreamStats& s) {
  const bool any = s.events > 0;
  return fmt::format(
      "{{\"events\": {}, \"t_begin_s\": {}, \"t_end_s\": {}, \"mean_rate_evs\": {:.3f}, \"peak_rate_evs\": {:.3f}}}",
      s.events, any ? FormatStampSec(s.t_begin_ns) : "null", any ? FormatStampSec(s.t_end_ns) : "null",
      s.mean_rate_evs, s.peak_rate_evs);
}

std::string TextStream(const StreamStats& s) {
  if (s.events == 0) return "0 events";
  return fmt::format("{} events, t {} .. {} s ({:.3f} s), mean {:.0f} ev/s, peak {:.0f} ev/s (10 ms bins)", s.events,
                     FormatStampSec(s.t_begin_ns), FormatStampSec(s.t_end_ns), NsToSec(s.t_end_ns - s.t_begin_ns),
                     s.mean_rate_evs, s.peak_rate_evs);
}

}  // namespace

CommandFn AddInfoCommand(CLI::App& app) {
  struct Args {
    std::string seq, format = "auto", calib, gt;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("info", "summary of a recording (format, events, rates, calibration, GT)");
  sub->add_option("sequence", a->seq, "recording: DSEC folder, MVSEC *_data.hdf5 (or its folder), RPG text folder")
      ->required();
  sub->add_option("--format", a->format, "auto|dsec|mvsec|rpg")->capture_default_str();
  sub->add_option("--calib", a->calib, "calibration override (cam_to_cam.yaml, camchain yaml, or folder with left/right.yaml)");
  sub->add_option("--gt", a->gt, "ground truth TUM file (T_world_left)");
  sub->add_flag("--json", a->json,
                "one JSON object {format, width, height, baseline_m, left:{events, t_begin_s, t_end_s, mean_rate_evs, "
                "peak_rate_evs}, right:{...}, gt:{poses, t_begin_s, t_end_s} or null}");
  return [a]() {
    OpenOptions open;
    open.format = EnumFromString<DatasetFormat, UsageError>(a->format, DatasetFormatNames(), "--format");
    open.calib = a->calib;
    open.gt = a->gt;
    open.rectify = false;
    const Sequence seq = OpenSequence(a->seq, open);
    const SequenceStats st = ComputeSequenceStats(seq, 10 * kNsPerMs);
    const char* format = EnumToString(seq.format, DatasetFormatNames());
    if (a->json) {
      std::string gt = "null";
      if (seq.gt) {
        gt = fmt::format("{{\"poses\": {}, \"t_begin_s\": {}, \"t_end_s\": {}}}", seq.gt->size(),
                         FormatStampSec(seq.gt->t_begin_ns()), FormatStampSec(seq.gt->t_end_ns()));
      }
      std::printf("%s\n", fmt::format("{{\"format\": {}, \"width\": {}, \"height\": {}, \"baseline_m\": {:.6f}, "
                                      "\"left\": {}, \"right\": {}, \"gt\": {}}}",
                                      JsonString(format), seq.rig.left.width, seq.rig.left.height,
                                      seq.rig.Baseline(), JsonStream(st.left), JsonStream(st.right), gt)
                              .c_str());
      return 0;
    }
    std::printf("%s", fmt::format("format       {}\n"
                                  "sequence     {} ({})\n"
                                  "resolution   {} x {} (rectified {} x {})\n"
                                  "calibration  {}: fx {:.3f} px, baseline {:.6f} m\n"
                                  "rectify map  {}\n"
                                  "left         {}\n"
                                  "right        {}\n",
                                  format, seq.name, seq.path, seq.rig.left.width, seq.rig.left.height,
                                  seq.rig.rect_width, seq.rig.rect_height, seq.calib_source, seq.rig.fx(),
                                  seq.rig.Baseline(),
                                  seq.rectify_map_left.empty() ? std::string("calibration LUT")
                                                               : seq.rectify_map_left + ", " + seq.rectify_map_right,
                                  TextStream(st.left), TextStream(st.right))
                          .c_str());
    if (seq.gt) {
      std::printf("%s", fmt::format("ground truth {} poses, t {} .. {} s ({})\n", seq.gt->size(),
                                    FormatStampSec(seq.gt->t_begin_ns()), FormatStampSec(seq.gt->t_end_ns()),
                                    seq.gt_source)
                            .c_str());
    } else {
      std::printf("ground truth none\n");
    }
    return 0;
  };
}

}  // namespace the_sean::apps
