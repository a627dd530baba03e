#pragma once
/// \file
/// Export of the published local maps of a run (`run --save-maps`), for viewing in Open3D,
/// CloudCompare, MeshLab or PCL and for comparing maps across methods.
///
/// Every k-th new tracking reference (the SGM map of an initialisation or a published depth frame)
/// becomes `<dir>/map_<index, 6 digits>.ply`: PLY 1.0, binary little endian, one vertex per map
/// point with
///   x, y, z (float)       p_world = T_world_ref p_ref [m], the estimator's world (the frame of
///                         trajectory.txt: rect_left at the first initialisation);
///   inv_depth (float)     rho = 1 / z_ref [1/m] (z_ref = depth in the map's rectified left camera);
///   inv_depth_sigma (float) sqrt(sigma^2 of rho) [1/m];
///   age (int)             ESVO fusion count.
/// `<dir>/maps.csv` lists them: `index,t,points,file,tx,ty,tz,qx,qy,qz,qw` with T_world_ref in TUM
/// order (translation [m], unit quaternion, qw >= 0) and t in seconds. The files are written into
/// `<dir>.partial` while the run goes on and the whole folder replaces `<dir>` on Commit() (the
/// maps of an earlier run in it are removed then); an exporter destroyed without Commit (a failed
/// run) removes `<dir>.partial` and leaves `<dir>` as it was.
///
/// With an overlay camera set (SetOverlay), each exported map also gets `map_<index>.png`: the left
/// rectified time surface the map was built from, in grey, with every map point drawn at its
/// projection x = P_left p_ref (nearest pixel) in the jet colour of its inverse depth,
/// (rho - rho_min) / (rho_max - rho_min) clamped to [0, 1] (blue near rho_min = far, red near rho_max
/// = near): ESVO's depth-over-TS view.

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <string>

#include "the_sean/geometry/se3.hpp"
#include "the_sean/mapping/mapper.hpp"
#include "the_sean/representation/time_surface.hpp"
#include "the_sean/util/fs.hpp"

namespace the_sean {

/// The PLY file of one map (the bytes described above).
std::string MapPly(const ReferenceMap& map);
/// The overlay image (CV_8UC3) of `map` on the 8-bit time surface `ts` (CV_8U, rectified left).
cv::Mat MapOverlay(const ReferenceMap& map, const cv::Mat& ts, const Mat34& P_left, double inv_depth_min,
                   double inv_depth_max);

/// PNG file bytes of an 8-bit image (CV_8UC1 grey, or CV_8UC3 in OpenCV's BGR order), lossless
/// (libpng's simplified API; OpenCV's imgcodecs is not linked).
std::string EncodePng(const cv::Mat& image);

class MapExporter {
 public:
  /// Writes every `every`-th map (1 = all, >= 1), published as `dir` on Commit().
  MapExporter(const std::string& dir, int every);
  ~MapExporter();
  MapExporter(const MapExporter&) = delete;
  MapExporter& operator=(const MapExporter&) = delete;
  /// Also write the PNG overlay of every exported map (inverse-depth colour range [min, max] 1/m).
  void SetOverlay(const Mat34& P_left, double inv_depth_min, double inv_depth_max);
  /// Counts the map; writes it if its count is 1, 1 + every, 1 + 2 every, ... (and its overlay when
  /// one is set and `ts` is given).
  void Add(const ReferenceMap& map, const TimeSurfaceFrame* ts = nullptr);
  /// Publishes maps.csv and the folder (replacing an existing `dir`).
  void Commit();
  int64_t seen() const { return seen_; }
  int64_t written() const { return written_; }

 private:
  int every_;                    // checked before anything is created
  std::string final_dir_, dir_;  // dir_ = final_dir_ + ".partial" until Commit
  bool committed_ = false;
  int64_t seen_ = 0, written_ = 0;
  struct Overlay {
    Mat34 P_left;
    double rho_min, rho_max;
  };
  std::optional<Overlay> overlay_;
  AtomicFileWriter index_;
};

}  // namespace the_sean
