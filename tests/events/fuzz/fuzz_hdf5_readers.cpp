// libFuzzer target: arbitrary bytes as a DSEC events.h5 and as an MVSEC _data.hdf5 (written to a
// temporary file, read to the end). Only DataError may escape the readers. Seed the corpus with
// files written by the tests (e.g. TSB_KEEP_TEST_DIRS=1 test_events_io_fuzz).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "formats.hpp"
#include "the_sean/util/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace the_sean;
  static const std::string path = "/tmp/tsb_fuzz_hdf5_" + std::to_string(::getpid()) + ".h5";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  for (int mvsec = 0; mvsec < 2; ++mvsec) {
    try {
      auto s = mvsec ? internal::OpenMvsecStream(path, "davis/left/events", 346, 260, 512)
                     : internal::OpenDsecStream(path, 640, 480, 512);
      EventArray e;
      while (s->Next(512, &e)) e.clear();
    } catch (const DataError&) {
    }
  }
  return 0;
}
