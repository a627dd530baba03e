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
/// order (translation [m], unit quaternion, qw >= 0) and t in seconds. Each file is written
/// atomically; maps.csv appears on Commit() only, so a failed run leaves no index.

#include <cstdint>
#include <string>

#include "the_sean/mapping/mapper.hpp"
#include "the_sean/util/fs.hpp"

namespace the_sean {

/// The PLY file of one map (the bytes described above).
std::string MapPly(const ReferenceMap& map);

class MapExporter {
 public:
  /// Writes every `every`-th map (1 = all, >= 1) into `dir` (created if missing).
  MapExporter(const std::string& dir, int every);
  /// Counts the map; writes it if its count is 1, 1 + every, 1 + 2 every, ...
  void Add(const ReferenceMap& map);
  /// Publishes maps.csv.
  void Commit() { index_.Commit(); }
  int64_t seen() const { return seen_; }
  int64_t written() const { return written_; }

 private:
  std::string dir_;
  int every_;
  int64_t seen_ = 0, written_ = 0;
  AtomicFileWriter index_;
};

}  // namespace the_sean
