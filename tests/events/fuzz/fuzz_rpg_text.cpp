// libFuzzer target: RPG event text through RpgTextParser (DataError is the only allowed outcome
// besides valid events). Build: cmake -DTSB_ENABLE_FUZZERS=ON -DCMAKE_CXX_COMPILER=clang++ ...;
// run: ./fuzz_rpg_text -max_total_time=300 CORPUS_DIR
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "formats.hpp"
#include "the_sean/util/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace the_sean;
  internal::RpgTextParser parser("fuzz.txt", 240, 180);
  EventArray out;
  const char* p = reinterpret_cast<const char*>(data);
  const char* end = p + size;
  try {
    while (p < end) p = parser.Parse(p, end, true, 64, &out);
  } catch (const DataError&) {
    return 0;
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (out.x[i] >= 240 || out.y[i] >= 180 || out.p[i] > 1 || (i > 0 && out.t_ns[i] < out.t_ns[i - 1])) std::abort();
  }
  return 0;
}
