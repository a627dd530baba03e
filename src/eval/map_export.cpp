#include "the_sean/eval/map_export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "the_sean/geometry/trajectory.hpp"
#include "the_sean/util/error.hpp"

namespace the_sean {

namespace {
// Little-endian bytes of a 32-bit value, whatever the host order.
void PutLe32(uint32_t v, std::string* out) {
  for (int b = 0; b < 4; ++b) out->push_back(static_cast<char>((v >> (8 * b)) & 0xffu));
}
void PutFloat(float f, std::string* out) {
  uint32_t v;
  std::memcpy(&v, &f, 4);
  PutLe32(v, out);
}
}  // namespace

std::string MapPly(const ReferenceMap& map) {
  const std::size_t n = map.points_ref.size();
  TSB_ENSURE(map.inv_depth_variance.size() == n && map.age.size() == n, InternalError,
             "reference map with {} points has {} variances and {} ages", n, map.inv_depth_variance.size(),
             map.age.size());
  std::string s = fmt::format(
      "ply\nformat binary_little_endian 1.0\n"
      "comment the_sean_bench published map at t = {} s; x y z in the estimator world [m]\n"
      "element vertex {}\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property float inv_depth\nproperty float inv_depth_sigma\nproperty int age\nend_header\n",
      FormatStampSec(map.t_ns), n);
  s.reserve(s.size() + 24 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = map.points_ref[i];
    const Vec3 w = map.T_world_ref * p;
    for (int k = 0; k < 3; ++k) PutFloat(static_cast<float>(w[k]), &s);
    PutFloat(static_cast<float>(1.0 / p.z()), &s);
    PutFloat(std::sqrt(std::max(0.0f, map.inv_depth_variance[i])), &s);
    PutLe32(static_cast<uint32_t>(static_cast<int32_t>(map.age[i])), &s);
  }
  return s;
}

MapExporter::MapExporter(const std::string& dir, int every)
    : dir_(dir), every_(every), index_(JoinPath(dir, "maps.csv")) {
  TSB_ENSURE(every >= 1, UsageError, "--maps-every must be >= 1, got {}", every);
  index_.Write("index,t,points,file,tx,ty,tz,qx,qy,qz,qw\n");
}

void MapExporter::Add(const ReferenceMap& map) {
  ++seen_;
  if ((seen_ - 1) % every_ != 0) return;
  const std::string file = fmt::format("map_{:06d}.ply", seen_ - 1);
  WriteFileAtomic(JoinPath(dir_, file), MapPly(map));
  Trajectory one;
  one.Push(map.t_ns, map.T_world_ref);
  std::string tum = FormatTum(one);  // "t tx ty tz qx qy qz qw\n"
  const std::size_t sp = tum.find(' ');
  std::string pose = tum.substr(sp + 1);
  for (char& c : pose) c = c == ' ' ? ',' : c;
  index_.Write(fmt::format("{},{},{},{},{}", seen_ - 1, tum.substr(0, sp), map.points_ref.size(), file, pose));
  ++written_;
}

}  // namespace the_sean
