#include "the_sean/util/fs.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "the_sean/util/error.hpp"
#include "the_sean/util/rng.hpp"
#include "the_sean/util/timer.hpp"

namespace the_sean {

namespace fs = std::filesystem;

void MakeDirs(const std::string& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec && !fs::is_directory(dir)) TSB_THROW(IoError, "cannot create directory '{}': {}", dir, ec.message());
}

namespace {
std::string TempPathFor(const std::string& path) {
  return fmt::format("{}.tmp.{}.{:x}", path, ::getpid(), Mix64(static_cast<uint64_t>(WallNs())) & 0xffffff);
}
}  // namespace

AtomicFileWriter::AtomicFileWriter(const std::string& path) : path_(path), tmp_(TempPathFor(path)) {
  const fs::path p(path);
  if (p.has_parent_path()) MakeDirs(p.parent_path().string());
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (f_ == nullptr) TSB_THROW(IoError, "cannot write '{}'", path);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (f_ != nullptr) {
    std::fclose(f_);
    std::remove(tmp_.c_str());
  }
}

void AtomicFileWriter::Write(std::string_view bytes) {
  TSB_ENSURE(f_ != nullptr, IoError, "'{}' was already committed", path_);
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), f_) != bytes.size()) {
    TSB_THROW(IoError, "cannot write '{}' (disk full?)", path_);
  }
}

void AtomicFileWriter::Commit() {
  if (f_ == nullptr) return;
  const bool ok = std::fflush(f_) == 0;
  std::fclose(f_);
  f_ = nullptr;
  std::error_code ec;
  if (ok) fs::rename(tmp_, path_, ec);
  if (!ok || ec) {
    std::remove(tmp_.c_str());
    TSB_THROW(IoError, "cannot write '{}'{}", path_, ok ? ": " + ec.message() : " (disk full?)");
  }
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  AtomicFileWriter out(path);
  out.Write(content);
  out.Commit();
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) TSB_THROW(IoError, "cannot open '{}'", path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool FileExists(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

bool DirExists(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

uint64_t FileSize(const std::string& path) {
  std::error_code ec;
  const auto s = fs::file_size(path, ec);
  if (ec) TSB_THROW(IoError, "cannot stat '{}': {}", path, ec.message());
  return s;
}

std::string JoinPath(const std::string& a, const std::string& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return (fs::path(a) / b).string();
}

double PeakRssMb() {
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;  // ru_maxrss is in kB on Linux
}

double CurrentRssMb() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return 0.0;
  long pages = 0, resident = 0;
  const int n = std::fscanf(f, "%ld %ld", &pages, &resident);
  std::fclose(f);
  if (n != 2) return 0.0;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

}  // namespace the_sean
