#include "temp_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"

namespace the_sean::internal {

TempFile::TempFile(std::string final_path) : final_(std::move(final_path)) {
  static std::atomic<int> counter{0};
  const std::filesystem::path p(final_);
  if (p.has_parent_path()) MakeDirs(p.parent_path().string());
  tmp_ = fmt::format("{}.tmp.{}.{}", final_, ::getpid(), counter++);
}

TempFile::~TempFile() {
  if (!committed_) std::remove(tmp_.c_str());
}

void TempFile::Commit() {
  std::error_code ec;
  std::filesystem::rename(tmp_, final_, ec);
  if (ec) TSB_THROW(IoError, "{}: cannot move the finished file into place: {}", final_, ec.message());
  committed_ = true;
}

}  // namespace the_sean::internal
