#include "testing/test_utils.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>

namespace the_sean::testing {

std::string SharedData(const std::string& relative) { return std::string(TSB_SHARED_DATA_DIR) + "/" + relative; }
std::string SourcePath(const std::string& relative) { return std::string(TSB_SOURCE_DIR) + "/" + relative; }
std::string BinaryPath(const std::string& relative) { return std::string(TSB_BINARY_DIR) + "/" + relative; }

TempDir::TempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string test = info != nullptr ? fmt::format("{}.{}", info->test_suite_name(), info->name()) : "global";
  path_ = fmt::format("{}/test_scratch/{}_{}_{}_{}", TSB_BINARY_DIR, test, tag, ::getpid(), counter++);
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  if (std::getenv("TSB_KEEP_TEST_DIRS") == nullptr) {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
}

}  // namespace the_sean::testing
