#pragma once
/// \file
/// Internal: a temporary output file beside its final name, renamed on Commit and removed if
/// never committed (writers must not leave truncated files under final names).

#include <string>

namespace the_sean::internal {

class TempFile {
 public:
  explicit TempFile(std::string final_path);
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile();
  const std::string& path() const { return tmp_; }
  const std::string& final_path() const { return final_; }
  /// Renames the temporary to the final name (IoError on failure).
  void Commit();

 private:
  std::string final_, tmp_;
  bool committed_ = false;
};

}  // namespace the_sean::internal
