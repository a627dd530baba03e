#pragma once
/// \file
/// File helpers. Outputs are written atomically (temporary file in the same directory, then
/// rename), so a failure never leaves a half-written or corrupted result behind.

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace the_sean {

/// Writes `content` to `path` atomically; creates parent directories. Throws IoError.
void WriteFileAtomic(const std::string& path, const std::string& content);
/// A file written as a stream and published atomically: the bytes go to a temporary file beside
/// `path`, Commit() renames it to `path`; destroyed without Commit() (an exception, a failed run)
/// it removes the temporary file and leaves any existing `path` untouched. Throws IoError.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::string& path);  ///< creates parent directories
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  void Write(std::string_view bytes);
  void Commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
};

/// Whole file as a string. Throws IoError naming the file.
std::string ReadFile(const std::string& path);
/// Creates `dir` and parents if missing. Throws IoError.
void MakeDirs(const std::string& dir);
bool FileExists(const std::string& path);
bool DirExists(const std::string& path);
/// Size in bytes (throws IoError if missing).
uint64_t FileSize(const std::string& path);
/// Path join with one '/'.
std::string JoinPath(const std::string& a, const std::string& b);

/// Peak resident set size of this process [MB] (getrusage).
double PeakRssMb();
/// Current resident set size [MB] (/proc/self/statm), 0 if unavailable.
double CurrentRssMb();

}  // namespace the_sean
