#pragma once
/// \file
/// Test helpers: paths of ../shared/data and the source tree, RAII temporary directories,
/// Eigen approximate-equality matcher.

#include <gmock/gmock.h>

#include <string>

namespace the_sean::testing {

/// Absolute path under ../shared/data (real calibrations, trajectories, APE goldens).
std::string SharedData(const std::string& relative);
/// Absolute path under the source tree.
std::string SourcePath(const std::string& relative);
/// Absolute path under the build tree.
std::string BinaryPath(const std::string& relative);

/// A fresh directory under the build tree's test scratch area, removed on destruction
/// (kept if TSB_KEEP_TEST_DIRS is set in the environment).
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "tmp");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

MATCHER_P2(EigenNear, expected, tol, "") {
  if (arg.rows() != expected.rows() || arg.cols() != expected.cols()) return false;
  const double d = (arg - expected).cwiseAbs().maxCoeff();
  *result_listener << "max abs difference " << d;
  return d <= tol;
}

}  // namespace the_sean::testing
