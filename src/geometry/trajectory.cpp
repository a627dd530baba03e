#include "the_sean/geometry/trajectory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/parse.hpp"

namespace the_sean {

void Trajectory::Push(int64_t t_ns, const SE3& T_world_body) {
  if (!stamps_ns_.empty() && t_ns <= stamps_ns_.back()) {
    TSB_THROW(DataError, "trajectory stamps must strictly increase: {} after {}", FormatStampSec(t_ns),
              FormatStampSec(stamps_ns_.back()));
  }
  stamps_ns_.push_back(t_ns);
  poses_.push_back(T_world_body);
}

void Trajectory::clear() {
  stamps_ns_.clear();
  poses_.clear();
}

bool Trajectory::Interpolate(int64_t t_ns, SE3* T) const {
  if (stamps_ns_.empty() || t_ns < stamps_ns_.front() || t_ns > stamps_ns_.back()) return false;
  const auto it = std::lower_bound(stamps_ns_.begin(), stamps_ns_.end(), t_ns);
  const std::size_t i = static_cast<std::size_t>(it - stamps_ns_.begin());
  if (*it == t_ns) {
    *T = poses_[i];
    return true;
  }
  const double s = static_cast<double>(t_ns - stamps_ns_[i - 1]) / static_cast<double>(stamps_ns_[i] - stamps_ns_[i - 1]);
  *T = InterpolatePose(poses_[i - 1], poses_[i], s);
  return true;
}

Trajectory Trajectory::Slice(int64_t t0_ns, int64_t t1_ns) const {
  Trajectory out;
  for (std::size_t i = 0; i < size(); ++i) {
    if (stamps_ns_[i] >= t0_ns && stamps_ns_[i] <= t1_ns) out.Push(stamps_ns_[i], poses_[i]);
  }
  return out;
}

Trajectory Trajectory::RightMultiplied(const SE3& T_body_new) const {
  Trajectory out = *this;
  for (auto& T : out.poses_) T = T * T_body_new;
  return out;
}

Trajectory Trajectory::LeftMultiplied(const SE3& T_new_world) const {
  Trajectory out = *this;
  for (auto& T : out.poses_) T = T_new_world * T;
  return out;
}

std::string FormatStampSec(int64_t t_ns) {
  const bool neg = t_ns < 0;
  const uint64_t a = neg ? static_cast<uint64_t>(-(t_ns + 1)) + 1 : static_cast<uint64_t>(t_ns);
  return fmt::format("{}{}.{:09d}", neg ? "-" : "", a / 1000000000ULL, a % 1000000000ULL);
}

Trajectory ParseTum(const std::string& text, const std::string& name) {
  Trajectory traj;
  std::size_t pos = 0;
  int line_no = 0;
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF && static_cast<unsigned char>(text[1]) == 0xBB &&
      static_cast<unsigned char>(text[2]) == 0xBF) {
    pos = 3;  // UTF-8 BOM, tolerated as evo does
  }
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    std::size_t end = eol;
    if (end > pos && text[end - 1] == '\r') --end;
    ++line_no;
    const char* p = text.data() + pos;
    const char* e = text.data() + end;
    pos = eol + 1;
    // Skip blank lines and comments.
    const char* q = p;
    while (q < e && (*q == ' ' || *q == '\t')) ++q;
    if (q == e || *q == '#') continue;
    // Split on single spaces/tabs; count fields.
    std::string_view fields[9];
    int n = 0;
    const char* f = q;
    while (f < e) {
      const char* g = f;
      while (g < e && *g != ' ' && *g != '\t' && *g != ',') ++g;
      if (n < 9) fields[n] = std::string_view(f, static_cast<std::size_t>(g - f));
      ++n;
      while (g < e && (*g == ' ' || *g == '\t' || *g == ',')) ++g;
      f = g;
    }
    if (n != 8) {
      TSB_THROW(DataError, "{}:{}: expected 8 fields 't tx ty tz qx qy qz qw', got {}", name, line_no, n);
    }
    int64_t t_ns = 0;
    if (!ParseSecondsToNs(fields[0], &t_ns)) {
      TSB_THROW(DataError, "{}:{}: field 1 (timestamp) '{}' is not a number", name, line_no, std::string(fields[0]));
    }
    double v[7];
    for (int k = 0; k < 7; ++k) {
      if (!ParseDouble(fields[k + 1], &v[k]) || !std::isfinite(v[k])) {
        TSB_THROW(DataError, "{}:{}: field {} '{}' is not a finite number", name, line_no, k + 2,
                  std::string(fields[k + 1]));
      }
    }
    const Eigen::Quaterniond q_wb(v[6], v[3], v[4], v[5]);
    if (q_wb.norm() < 1e-9) TSB_THROW(DataError, "{}:{}: zero quaternion", name, line_no);
    if (!traj.empty() && t_ns <= traj.t_end_ns()) {
      TSB_THROW(DataError, "{}:{}: timestamp {} does not increase (previous {})", name, line_no,
                FormatStampSec(t_ns), FormatStampSec(traj.t_end_ns()));
    }
    traj.Push(t_ns, MakeSE3(q_wb, Vec3(v[0], v[1], v[2])));
  }
  if (traj.empty()) TSB_THROW(DataError, "{}: no poses (empty trajectory file)", name);
  return traj;
}

Trajectory ReadTum(const std::string& path) { return ParseTum(ReadFile(path), path); }

std::string FormatTumPose(const SE3& T, char sep) {
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  const Vec3 t = T.translation();
  return fmt::format("{:.9f}{}{:.9f}{}{:.9f}{}{:.9f}{}{:.9f}{}{:.9f}{}{:.9f}", t.x(), sep, t.y(), sep, t.z(), sep, q.x(),
                     sep, q.y(), sep, q.z(), sep, q.w());
}

std::string FormatTum(const Trajectory& traj) {
  std::string s;
  s.reserve(traj.size() * 110);
  for (std::size_t i = 0; i < traj.size(); ++i) {
    s += FormatStampSec(traj.stamp_ns(i)) + ' ' + FormatTumPose(traj.pose(i)) + '\n';
  }
  return s;
}

void WriteTum(const std::string& path, const Trajectory& traj) { WriteFileAtomic(path, FormatTum(traj)); }

}  // namespace the_sean
