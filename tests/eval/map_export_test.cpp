// Map export (`run --save-maps`): PLY bytes against hand-built maps, the every-k selection and
// atomic index, and on a simulated twin the exported clouds against the twin's exact depth.
#include "the_sean/eval/map_export.hpp"

#include <png.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "testing/test_utils.hpp"
#include "the_sean/eval/depth_eval.hpp"
#include "the_sean/events/sequence.hpp"
#include "the_sean/events/sim/twin.hpp"
#include "the_sean/pipeline/presets.hpp"
#include "the_sean/pipeline/runner.hpp"
#include "the_sean/util/fs.hpp"

#include <opencv2/imgproc.hpp>

namespace the_sean {
namespace {

struct PlyVertex {
  float x, y, z, inv_depth, sigma;
  int32_t age;
};

// Reads the PLY layout MapPly documents (and fails the test on anything else).
std::vector<PlyVertex> ReadMapPly(const std::string& path, std::string* header_out = nullptr) {
  const std::string s = ReadFile(path);
  const std::size_t end = s.find("end_header\n");
  EXPECT_NE(end, std::string::npos) << path;
  if (end == std::string::npos) return {};
  const std::string header = s.substr(0, end + 11);
  if (header_out != nullptr) *header_out = header;
  std::istringstream in(header);
  std::string line;
  std::vector<std::string> props;
  long n = -1;
  while (std::getline(in, line)) {
    if (line.rfind("element vertex ", 0) == 0) n = std::stol(line.substr(15));
    if (line.rfind("property ", 0) == 0) props.push_back(line.substr(9));
  }
  EXPECT_EQ(header.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  EXPECT_EQ(props, (std::vector<std::string>{"float x", "float y", "float z", "float inv_depth",
                                             "float inv_depth_sigma", "int age"}));
  EXPECT_EQ(s.size() - header.size(), static_cast<std::size_t>(n) * 24) << "payload size of " << path;
  std::vector<PlyVertex> v(static_cast<std::size_t>(std::max(0L, n)));
  for (std::size_t i = 0; i < v.size() && header.size() + 24 * (i + 1) <= s.size(); ++i) {
    const unsigned char* b = reinterpret_cast<const unsigned char*>(s.data() + header.size() + 24 * i);
    uint32_t w[6];
    for (int k = 0; k < 6; ++k) {
      w[k] = uint32_t(b[4 * k]) | uint32_t(b[4 * k + 1]) << 8 | uint32_t(b[4 * k + 2]) << 16 | uint32_t(b[4 * k + 3]) << 24;
    }
    std::memcpy(&v[i].x, &w[0], 4);
    std::memcpy(&v[i].y, &w[1], 4);
    std::memcpy(&v[i].z, &w[2], 4);
    std::memcpy(&v[i].inv_depth, &w[3], 4);
    std::memcpy(&v[i].sigma, &w[4], 4);
    std::memcpy(&v[i].age, &w[5], 4);
  }
  return v;
}

ReferenceMap HandMap(int64_t t_ns, double shift) {
  ReferenceMap m;
  m.t_ns = t_ns;
  m.T_world_ref = MakeSE3(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3(0.2, -1.0, 0.5).normalized())),
                          Vec3(1.5 + shift, -0.25, 2.0));
  m.points_ref = {Vec3(0.1, -0.2, 1.25), Vec3(-0.5, 0.4, 2.5), Vec3(0.0, 0.0, 4.0)};
  m.inv_depth_variance = {1e-4f, 4e-6f, 0.0f};
  m.age = {0, 2, 7};
  return m;
}

struct IndexRow {
  int index;
  std::string t, file;
  long points;
  SE3 T_world_ref;
};

std::vector<IndexRow> ReadIndex(const std::string& path) {
  std::istringstream in(ReadFile(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "index,t,points,file,tx,ty,tz,qx,qy,qz,qw");
  std::vector<IndexRow> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    EXPECT_EQ(f.size(), 11u) << line;
    if (f.size() != 11) continue;
    const Eigen::Quaterniond q(std::stod(f[10]), std::stod(f[7]), std::stod(f[8]), std::stod(f[9]));
    rows.push_back({std::stoi(f[0]), f[1], f[3], std::stol(f[2]),
                    MakeSE3(q, Vec3(std::stod(f[4]), std::stod(f[5]), std::stod(f[6])))});
  }
  return rows;
}

TEST(MapExport, PlyHoldsWorldPointsInverseDepthSigmaAndAge) {
  const ReferenceMap m = HandMap(1'500'000'000'123'456'789, 0.0);
  testing::TempDir dir("map_ply");
  WriteFileAtomic(dir / "m.ply", MapPly(m));
  std::string header;
  const std::vector<PlyVertex> v = ReadMapPly(dir / "m.ply", &header);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_NE(header.find("t = 1500000000.123456789 s"), std::string::npos) << header;
  for (std::size_t i = 0; i < 3; ++i) {
    const Vec3 w = m.T_world_ref * m.points_ref[i];
    EXPECT_NEAR(v[i].x, w.x(), 1e-6 * std::abs(w.x()) + 1e-7);
    EXPECT_NEAR(v[i].y, w.y(), 1e-6 * std::abs(w.y()) + 1e-7);
    EXPECT_NEAR(v[i].z, w.z(), 1e-6 * std::abs(w.z()) + 1e-7);
    EXPECT_FLOAT_EQ(v[i].inv_depth, static_cast<float>(1.0 / m.points_ref[i].z()));
    EXPECT_FLOAT_EQ(v[i].sigma, std::sqrt(m.inv_depth_variance[i]));
    EXPECT_EQ(v[i].age, m.age[i]);
  }
  // The world transform is applied (not the identity): the first point moves by metres.
  EXPECT_GT((Vec3(v[0].x, v[0].y, v[0].z) - m.points_ref[0]).norm(), 1.0);
}

TEST(MapExport, EveryKthMapAndIndexOnlyOnCommit) {
  testing::TempDir dir("map_every");
  const std::string out = dir / "maps";
  {
    MapExporter ex(out, 2);
    for (int k = 0; k < 5; ++k) ex.Add(HandMap(1'000'000'000 + k * 10'000'000LL, 0.1 * k));
    EXPECT_EQ(ex.seen(), 5);
    EXPECT_EQ(ex.written(), 3);
    EXPECT_FALSE(FileExists(out + "/maps.csv"));  // not before Commit
    ex.Commit();
  }
  const std::vector<IndexRow> rows = ReadIndex(out + "/maps.csv");
  ASSERT_EQ(rows.size(), 3u);
  for (int r = 0; r < 3; ++r) {
    const int k = 2 * r;
    EXPECT_EQ(rows[r].index, k);
    EXPECT_EQ(rows[r].file, fmt::format("map_{:06d}.ply", k));
    EXPECT_EQ(rows[r].t, fmt::format("1.{:09d}", k * 10'000'000));
    EXPECT_EQ(rows[r].points, 3);
    const ReferenceMap m = HandMap(0, 0.1 * k);
    EXPECT_THAT(rows[r].T_world_ref.matrix(), testing::EigenNear(m.T_world_ref.matrix(), 1e-8));
    EXPECT_EQ(ReadMapPly(out + "/" + rows[r].file).size(), 3u);
  }
  EXPECT_FALSE(FileExists(out + "/map_000001.ply"));
  EXPECT_FALSE(DirExists(out + ".partial"));
  // An exporter destroyed without Commit (a failed run) publishes nothing and leaves no staging folder.
  const std::string out2 = dir / "failed";
  {
    MapExporter ex(out2, 1);
    ex.Add(HandMap(1, 0.0));
    EXPECT_FALSE(DirExists(out2));  // staged until Commit
  }
  EXPECT_FALSE(DirExists(out2));
  EXPECT_FALSE(DirExists(out2 + ".partial"));
  EXPECT_THROW(MapExporter(dir / "bad", 0), UsageError);
}

// A failed run leaves the maps of an earlier run in the same folder as they were; a completed run
// replaces them as a whole (no file of the earlier run is left beside the new ones).
TEST(MapExport, EarlierMapsAreKeptByAFailedRunAndReplacedByACompletedOne) {
  testing::TempDir dir("map_replace");
  const std::string out = dir / "maps";
  {
    MapExporter ex(out, 1);
    for (int k = 0; k < 3; ++k) ex.Add(HandMap(1'000'000'000 + k * 10'000'000LL, 0.1 * k));
    ex.Commit();
  }
  const std::string index_before = ReadFile(out + "/maps.csv");
  const std::string ply2_before = ReadFile(out + "/map_000002.ply");
  {
    MapExporter ex(out, 1);
    ex.Add(HandMap(5'000'000'000, 0.7));  // different pose: a different map_000000.ply
  }  // no Commit
  EXPECT_EQ(ReadFile(out + "/maps.csv"), index_before);
  EXPECT_EQ(ReadFile(out + "/map_000002.ply"), ply2_before);
  EXPECT_FALSE(DirExists(out + ".partial"));
  {
    MapExporter ex(out, 1);
    ex.Add(HandMap(5'000'000'000, 0.7));
    ex.Commit();
  }
  const std::vector<IndexRow> rows = ReadIndex(out + "/maps.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].t, "5.000000000");
  EXPECT_FALSE(FileExists(out + "/map_000002.ply"));  // the earlier run's file is gone
  EXPECT_TRUE(FileExists(out + "/map_000000.ply"));
}

/// Decodes PNG bytes with libpng's read API into an 8-bit image of `channels` (BGR for 3).
cv::Mat DecodePng(const std::string& bytes, int channels, png_uint_32* width = nullptr) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_memory(&png, bytes.data(), bytes.size()) == 0) return {};
  if (width != nullptr) *width = png.width;
  png.format = channels == 3 ? PNG_FORMAT_BGR : PNG_FORMAT_GRAY;
  cv::Mat out(static_cast<int>(png.height), static_cast<int>(png.width), channels == 3 ? CV_8UC3 : CV_8UC1);
  if (png_image_finish_read(&png, nullptr, out.data, static_cast<png_int_32>(out.step[0]), nullptr) == 0) return {};
  return out;
}

// The PNG encoder is lossless: random BGR and grey images (odd sizes, a non-continuous ROI) decode
// to the same bytes; the file starts with the PNG signature and its IHDR names the size and
// colour type (2 = RGB, 0 = grey).
TEST(MapExport, PngEncodingIsLosslessAndWellFormed) {
  cv::Mat bgr(37, 53, CV_8UC3), grey(41, 29, CV_8UC1);
  cv::randu(bgr, 0, 256);
  cv::randu(grey, 0, 256);
  const cv::Mat roi = bgr(cv::Rect(3, 2, 40, 30));  // not continuous
  for (const cv::Mat* m : {static_cast<const cv::Mat*>(&bgr), static_cast<const cv::Mat*>(&grey), &roi}) {
    const std::string png = EncodePng(*m);
    ASSERT_GT(png.size(), 33u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(png.substr(12, 4), "IHDR");
    const auto be32 = [&](std::size_t o) {
      return (uint32_t(uint8_t(png[o])) << 24) | (uint32_t(uint8_t(png[o + 1])) << 16) |
             (uint32_t(uint8_t(png[o + 2])) << 8) | uint32_t(uint8_t(png[o + 3]));
    };
    EXPECT_EQ(be32(16), static_cast<uint32_t>(m->cols));
    EXPECT_EQ(be32(20), static_cast<uint32_t>(m->rows));
    EXPECT_EQ(static_cast<int>(png[25]), m->channels() == 3 ? 2 : 0);
    const cv::Mat back = DecodePng(png, m->channels());
    ASSERT_EQ(back.size(), m->size());
    EXPECT_EQ(cv::norm(back, *m, cv::NORM_INF), 0.0);
  }
  // The channel order is BGR in and out: a pure-blue pixel stays blue.
  cv::Mat blue(1, 1, CV_8UC3, cv::Scalar(255, 0, 0));
  const cv::Mat b = DecodePng(EncodePng(blue), 3);
  EXPECT_EQ(b.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 0, 0));
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_32F)), InternalError);
}

TEST(MapExport, OverlayDrawsEachPointInTheJetColourOfItsInverseDepthOverTheTimeSurface) {
  // K = [100 0 40; 0 100 30], 80 x 60; points at depth 1 / rho for rho = 0.5 (min), 1.25, 2.0 (max).
  Mat34 P = Mat34::Zero();
  P << 100, 0, 40, 0, 0, 100, 30, 0, 0, 0, 1, 0;
  ReferenceMap m;
  m.points_ref = {Vec3(0.0, 0.0, 2.0), Vec3(0.08, -0.08, 0.8), Vec3(-0.1, 0.05, 0.5), Vec3(5.0, 0.0, 1.0)};
  m.inv_depth_variance.assign(4, 0.0f);
  m.age.assign(4, 0);
  cv::Mat ts(60, 80, CV_8UC1);
  for (int v = 0; v < 60; ++v)
    for (int u = 0; u < 80; ++u) ts.at<uint8_t>(v, u) = static_cast<uint8_t>((3 * u + v) % 256);
  const cv::Mat out = MapOverlay(m, ts, P, 0.5, 2.0);
  ASSERT_EQ(out.type(), CV_8UC3);
  ASSERT_EQ(out.size(), ts.size());
  cv::Mat ramp(1, 256, CV_8UC1), jet;
  for (int i = 0; i < 256; ++i) ramp.at<uint8_t>(0, i) = static_cast<uint8_t>(i);
  cv::applyColorMap(ramp, jet, cv::COLORMAP_JET);
  // (u, v) = (40, 30) far (level 0), (50, 20) rho 1.25 (level 128), (20, 40) near (level 255).
  EXPECT_EQ(out.at<cv::Vec3b>(30, 40), jet.at<cv::Vec3b>(0, 0));
  EXPECT_EQ(out.at<cv::Vec3b>(20, 50), jet.at<cv::Vec3b>(0, 128));
  EXPECT_EQ(out.at<cv::Vec3b>(40, 20), jet.at<cv::Vec3b>(0, 255));
  // Every other pixel is the time surface in grey (the fourth point projects outside the image).
  int grey = 0;
  for (int v = 0; v < 60; ++v)
    for (int u = 0; u < 80; ++u) {
      const uint8_t g = ts.at<uint8_t>(v, u);
      grey += out.at<cv::Vec3b>(v, u) == cv::Vec3b(g, g, g) ? 1 : 0;
    }
  EXPECT_EQ(grey, 80 * 60 - 3);
}

// End to end on a 0.6 s demo twin (rpg_box calibration and trajectory, clean sensor, contrast
// 0.4 as in tests/pipeline): every new tracking reference of an esvo run is exported; reading the
// files back and taking them into each map's frame with maps.csv's pose gives the map's own points
// (float precision), and those points lie on the twin's exact surfaces: median relative depth
// error <= 5 %, issue 5's bound for mapping, with at least 90 % of the points on a surface.
TEST(MapExport, TwinRunMapsReadBackOntoTheExactSurfaces) {
  testing::TempDir dir("map_twin");
  TwinOptions o = PresetOptions("demo");
  o.data_dir = testing::SharedData("");
  o.duration_s = 0.6;
  o.threads = 2;
  o.events.clean = true;
  o.events.contrast_pos = o.events.contrast_neg = 0.4;
  SimulateTwin(o, dir / "twin");
  const Sequence seq = OpenSequence(dir / "twin");
  const TwinGroundTruth gt = LoadTwinGroundTruth(dir / "twin");
  const ResolvedConfig cfg = ResolveRunOptions("esvo", DatasetFamily(seq.format), {}, {});

  std::vector<ReferenceMap> seen;
  MapExporter ex(dir / "maps", 1);
  ex.SetOverlay(seq.rig.P_left, cfg.options.mapping.inv_depth_min, cfg.options.mapping.inv_depth_max);
  int with_ts = 0;
  RunControl control;
  control.progress = false;
  control.threads = 2;
  control.on_map = [&](const ReferenceMap& m, const TimeSurfaceFrame* ts) {
    seen.push_back(m);
    with_ts += ts != nullptr && ts->t_ns == m.t_ns ? 1 : 0;
    ex.Add(m, ts);
  };
  const RunSummary summary = RunPipeline(seq, cfg.options, control);
  ex.Commit();
  ASSERT_GE(seen.size(), 5u) << "maps " << summary.maps;
  EXPECT_EQ(with_ts, static_cast<int>(seen.size()));  // every map comes with the TS it was built from
  EXPECT_EQ(ex.written(), static_cast<int64_t>(seen.size()));

  const std::vector<IndexRow> rows = ReadIndex(dir / "maps/maps.csv");
  ASSERT_EQ(rows.size(), seen.size());
  std::vector<double> rel;
  int64_t points = 0, unscored = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const ReferenceMap& m = seen[k];
    EXPECT_EQ(rows[k].t, FormatStampSec(m.t_ns));
    const std::vector<PlyVertex> v = ReadMapPly(dir / ("maps/" + rows[k].file));
    ASSERT_EQ(v.size(), m.points_ref.size());
    ASSERT_EQ(rows[k].points, static_cast<long>(v.size()));
    const SE3 T_ref_world = rows[k].T_world_ref.inverse();
    std::vector<Vec3> back(v.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      back[i] = T_ref_world * Vec3(v[i].x, v[i].y, v[i].z);
      worst = std::max(worst, (back[i] - m.points_ref[i]).norm() / m.points_ref[i].norm());
    }
    EXPECT_LT(worst, 1e-5) << "map " << k;
    EXPECT_TRUE(FileExists(dir / fmt::format("maps/map_{:06d}.png", rows[k].index))) << "overlay of map " << k;
    cv::Mat depth;
    gt.RenderRectifiedDepth(m.t_ns, &depth);
    DepthPointErrors e = ScoreDepthPoints(back, depth, seq.rig.P_left);
    points += e.points;
    unscored += e.unscored;
    rel.insert(rel.end(), e.rel_err.begin(), e.rel_err.end());
  }
  const DepthErrorStats s = ComputeDepthErrorStats(&rel);
  EXPECT_LE(s.median_rel_err, 0.05) << s.points << " points";
  EXPECT_GE(static_cast<double>(points - unscored), 0.9 * static_cast<double>(points));
  std::printf("%zu maps, %lld points, median relative depth error %.2f %%, %.1f %% within 10 %%\n", rows.size(),
              static_cast<long long>(points), 100.0 * s.median_rel_err, s.within10_pct);
}

}  // namespace
}  // namespace the_sean
