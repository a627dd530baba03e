// Seeded mutation fuzzing of the readers.
//  - RPG text: mutated event files are parsed by RpgTextParser (random block sizes) and by the
//    file stream; the result must equal an obviously-correct reference parser (same events, or
//    an error on the same line), never anything else.
//  - HDF5 (DSEC compressed / uncompressed, MVSEC): mutated files are read in a forked child with
//    a watchdog; the child must finish with either valid events or one DataError line naming the
//    file -- no crash, no hang, no other exception.
// CI runs a short version; a long run: TSB_FUZZ_SCALE=100 [TSB_FUZZ_SEED=n] test_events_io_fuzz
// (see results/bench/events_io.md). Failing HDF5 inputs are kept in <build>/test_scratch/fuzz_failures.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string_view>

#include "formats.hpp"
#include "io_test_util.hpp"
#include "testing/test_utils.hpp"
#include "the_sean/events/writers.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/parse.hpp"
#include "the_sean/util/rng.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

int Scale() {
  const char* s = std::getenv("TSB_FUZZ_SCALE");
  return s != nullptr ? std::max(1, std::atoi(s)) : 1;
}
uint64_t Seed() {
  const char* s = std::getenv("TSB_FUZZ_SEED");
  return s != nullptr ? std::strtoull(s, nullptr, 10) : 20240611;
}

// ---- reference text parser ---------------------------------------------------------------------

struct RefResult {
  bool ok = true;
  int64_t bad_line = 0;
  EventArray events;
};

/// The layout rules written out token by token (split, then parse each field whole).
RefResult RefParse(const std::string& text, int width, int height) {
  RefResult r;
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string::npos) {
      lines.push_back(text.substr(start));
      break;
    }
    lines.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
  bool have_prev = false;
  int64_t prev = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::string l = lines[i];
    if (!l.empty() && l.back() == '\r') l.pop_back();
    std::vector<std::string> tok;
    std::string cur;
    for (char c : l) {
      if (c == ' ' || c == '\t') {
        if (!cur.empty()) tok.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    if (!cur.empty()) tok.push_back(cur);
    if (tok.empty() || tok[0][0] == '#') continue;
    auto fail = [&] {
      r.ok = false;
      r.bad_line = static_cast<int64_t>(i + 1);
      return r;
    };
    if (tok.size() != 4) return fail();
    int64_t t = 0, v[3] = {0, 0, 0};
    if (!ParseSecondsToNs(std::string_view(tok[0]), &t)) return fail();
    for (int k = 0; k < 3; ++k) {
      const auto res = std::from_chars(tok[k + 1].data(), tok[k + 1].data() + tok[k + 1].size(), v[k]);
      if (res.ec != std::errc() || res.ptr != tok[k + 1].data() + tok[k + 1].size()) return fail();
    }
    if (v[0] < 0 || v[0] >= width || v[1] < 0 || v[1] >= height || (v[2] != 0 && v[2] != 1)) return fail();
    if (have_prev && t < prev) return fail();
    prev = t;
    have_prev = true;
    r.events.push_back(static_cast<uint16_t>(v[0]), static_cast<uint16_t>(v[1]), t, static_cast<uint8_t>(v[2]));
  }
  return r;
}

std::string Mutate(const std::string& base, Rng* rng) {
  static const char kAlphabet[] = "0123456789 \t\n\r#-+.eE\0x\xff,";
  std::string s = base;
  const int ops = 1 + static_cast<int>(rng->UniformInt(6));
  for (int k = 0; k < ops && !s.empty(); ++k) {
    const std::size_t pos = rng->UniformInt(s.size());
    const char c = kAlphabet[rng->UniformInt(sizeof(kAlphabet) - 1)];
    switch (rng->UniformInt(7)) {
      case 0: s[pos] = c; break;
      case 1: s.insert(s.begin() + static_cast<std::ptrdiff_t>(pos), c); break;
      case 2: s.erase(pos, 1 + rng->UniformInt(8)); break;
      case 3: s.resize(pos); break;
      case 4: {  // duplicate a line (order violations)
        const std::size_t b = s.rfind('\n', pos), e = s.find('\n', pos);
        const std::size_t lb = b == std::string::npos ? 0 : b + 1;
        const std::string line = s.substr(lb, e == std::string::npos ? std::string::npos : e - lb + 1);
        s.insert(rng->UniformInt(s.size()), line);
        break;
      }
      case 5: s.insert(pos, std::to_string(rng->NextU64())); break;  // huge numbers
      case 6: s[pos] = static_cast<char>(rng->UniformInt(256)); break;
    }
  }
  return s;
}

std::string BaseText(uint64_t seed, const StereoRig& rig) {
  testing::EventSpec spec;
  spec.seed = seed;
  spec.n_per_camera = 150;
  spec.t0_ns = 1518196269 * kNsPerSec + 123456789;
  spec.quantum_ns = 1;
  const StereoEvents ev = testing::MakeEvents(spec, rig);
  std::string s = "# t x y p\n";
  for (std::size_t i = 0; i < ev.left.size(); ++i) {
    s += fmt::format("{} {} {} {}{}", FormatStampSec(ev.left.t_ns[i]), ev.left.x[i], ev.left.y[i], int(ev.left.p[i]),
                     i % 17 == 0 ? "\r\n" : "\n");
    if (i % 40 == 0) s += "  # comment\n\n";
  }
  return s;
}

TEST(FuzzRpgText, MutationsMatchReferenceParser) {
  const StereoRig rig = testing::RpgRig();
  TempDir dir("fuzz_text");
  Rng rng(Seed());
  const int iterations = 3000 * Scale();
  int errors = 0;
  for (int it = 0; it < iterations; ++it) {
    const std::string base = BaseText(rng.NextU64() % 8, rig);
    const std::string text = Mutate(base, &rng);
    const RefResult ref = RefParse(text, rig.left.width, rig.left.height);
    // In memory, random event budget per call.
    internal::RpgTextParser parser("mem.txt", rig.left.width, rig.left.height);
    EventArray got;
    std::string error;
    try {
      const char* p = text.data();
      const char* end = text.data() + text.size();
      while (p < end) p = parser.Parse(p, end, true, 1 + rng.UniformInt(50), &got);
    } catch (const DataError& e) {
      error = e.what();
    } catch (const std::exception& e) {
      FAIL() << "iteration " << it << ": unexpected exception " << e.what();
    }
    if (ref.ok) {
      ASSERT_TRUE(error.empty()) << "iteration " << it << ": reference accepts, parser says: " << error;
      ASSERT_TRUE(testing::SameEvents(got, ref.events)) << "iteration " << it;
    } else {
      ++errors;
      ASSERT_FALSE(error.empty()) << "iteration " << it << ": reference rejects line " << ref.bad_line;
      ASSERT_NE(error.find(fmt::format("mem.txt:{}:", ref.bad_line)), std::string::npos)
          << "iteration " << it << ": expected line " << ref.bad_line << ", got: " << error;
      ASSERT_EQ(error.find('\n'), std::string::npos) << error;
    }
    // Every 10th through the file stream (buffered blocks, lazy info scan).
    if (it % 10 == 0) {
      const std::string file = dir / "events.txt";
      testing::WriteBytes(file, text);
      std::string ferr;
      EventArray fgot;
      try {
        auto s = internal::OpenRpgStream(file, rig.left.width, rig.left.height, 1 + rng.UniformInt(64));
        while (s->Next(1 + rng.UniformInt(64), &fgot)) {
        }
        if (ref.ok) {
          ASSERT_EQ(s->info().num_events, static_cast<int64_t>(ref.events.size()));
          if (!ref.events.empty()) {
            ASSERT_EQ(s->info().t_begin_ns, ref.events.t_ns.front());
            ASSERT_EQ(s->info().t_end_ns, ref.events.t_ns.back());
          }
        }
      } catch (const DataError& e) {
        ferr = e.what();
      }
      if (ref.ok) {
        ASSERT_TRUE(ferr.empty()) << "iteration " << it << ": " << ferr;
        ASSERT_TRUE(testing::SameEvents(fgot, ref.events)) << "iteration " << it;
      } else {
        ASSERT_NE(ferr.find(fmt::format("{}:{}:", file, ref.bad_line)), std::string::npos) << ferr;
      }
    }
  }
  // The mutations must exercise both outcomes.
  EXPECT_GT(errors, iterations / 10);
  EXPECT_LT(errors, iterations);
}

// ---- HDF5 ----------------------------------------------------------------------------------------

enum ChildCode { kReadOk = 0, kDataError = 1, kOtherException = 2, kBadEvents = 3, kBadMessage = 4 };

/// Reads all events of `file` (DSEC or MVSEC layout); returns a ChildCode. Runs in the child.
int ReadInChild(const std::string& file, bool mvsec, int width, int height) {
  try {
    std::unique_ptr<internal::CameraStream> s =
        mvsec ? internal::OpenMvsecStream(file, "davis/left/events", width, height, 700)
              : internal::OpenDsecStream(file, width, height, 700);
    EventArray e;
    int64_t prev = std::numeric_limits<int64_t>::min();
    while (s->Next(700, &e)) {
      for (std::size_t i = 0; i < e.size(); ++i) {
        if (e.x[i] >= width || e.y[i] >= height || e.p[i] > 1 || e.t_ns[i] < prev) return kBadEvents;
        prev = e.t_ns[i];
      }
      e.clear();
    }
    s->SeekTo(s->info().t_begin_ns + 1000000);
    while (s->Next(700, &e)) e.clear();
    return kReadOk;
  } catch (const DataError& e) {
    const std::string m = e.what();
    return (m.find('\n') == std::string::npos && m.find(file) != std::string::npos) ? kDataError : kBadMessage;
  } catch (...) {
    return kOtherException;
  }
}

void FuzzHdf5(const std::string& good_file, bool mvsec, int width, int height, uint64_t seed, int iterations) {
  const std::string good = testing::ReadBytes(good_file);
  ASSERT_GT(good.size(), 1000u);
  Rng rng(seed);
  int ok = 0, data_errors = 0;
  for (int it = 0; it < iterations; ++it) {
    std::string bad = good;
    const int ops = 1 + static_cast<int>(rng.UniformInt(4));
    for (int k = 0; k < ops; ++k) {
      const std::size_t pos = rng.UniformInt(bad.size());
      switch (rng.UniformInt(5)) {
        case 0: bad[pos] = static_cast<char>(rng.UniformInt(256)); break;
        case 1: bad[pos] ^= static_cast<char>(1u << rng.UniformInt(8)); break;
        case 2:
          for (std::size_t i = pos; i < std::min(bad.size(), pos + 8); ++i) bad[i] = static_cast<char>(rng.UniformInt(256));
          break;
        case 3:  // plausible small integers in metadata fields
          bad[pos] = static_cast<char>(rng.UniformInt(4));
          break;
        case 4:
          if (rng.UniformInt(4) == 0) bad.resize(pos);
          break;
      }
    }
    const std::string file = good_file + ".mut";
    testing::WriteBytes(file, bad);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      alarm(30);  // watchdog: a hang becomes SIGALRM
      _exit(ReadInChild(file, mvsec, width, height));
    }
    int status = 0;
    waitpid(pid, &status, 0);
    const bool good_exit = WIFEXITED(status) && (WEXITSTATUS(status) == kReadOk || WEXITSTATUS(status) == kDataError);
    if (!good_exit) {
      const std::string keep_dir = testing::BinaryPath("test_scratch/fuzz_failures");
      MakeDirs(keep_dir);
      const std::string keep = fmt::format("{}/{}_seed{}_it{}.h5", keep_dir, mvsec ? "mvsec" : "dsec", seed, it);
      fs::copy_file(file, keep, fs::copy_options::overwrite_existing);
      FAIL() << "iteration " << it << " (seed " << seed << "): "
             << (WIFSIGNALED(status) ? fmt::format("killed by signal {}", WTERMSIG(status))
                                     : fmt::format("child exit code {}", WEXITSTATUS(status)))
             << "; input kept as " << keep;
    }
    (WEXITSTATUS(status) == kReadOk ? ok : data_errors)++;
  }
  ::testing::Test::RecordProperty("read_ok", ok);
  ::testing::Test::RecordProperty("data_errors", data_errors);
  EXPECT_GT(data_errors, 0);
}

class FuzzHdf5Files : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("fuzz_h5");
    testing::EventSpec spec;
    spec.seed = 8;
    spec.n_per_camera = 3000;
    spec.t0_ns = 36470 * kNsPerSec;
    DsecWriteOptions o;
    o.chunk_events = 512;
    o.t_offset_us = 36470 * 1000000LL;
    o.write_rectify_map = false;
    const StereoRig dsec = testing::DsecRig();
    auto wz = MakeDsecWriter(*dir_ / "zstd", dsec, o);
    testing::WriteAll(wz.get(), testing::MakeEvents(spec, dsec), 10 * kNsPerMs);
    o.compress = false;
    auto wr = MakeDsecWriter(*dir_ / "raw", dsec, o);
    testing::WriteAll(wr.get(), testing::MakeEvents(spec, dsec), 10 * kNsPerMs);
    spec.n_per_camera = 1500;
    const StereoRig mv = testing::MvsecRig();
    auto wm = MakeMvsecWriter(*dir_ / "mvsec", "x", mv);
    testing::WriteAll(wm.get(), testing::MakeEvents(spec, mv), 10 * kNsPerMs);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static TempDir* dir_;
};
TempDir* FuzzHdf5Files::dir_ = nullptr;

TEST_F(FuzzHdf5Files, DsecBloscZstd) { FuzzHdf5(*dir_ / "zstd/events/left/events.h5", false, 640, 480, Seed(), 120 * Scale()); }
TEST_F(FuzzHdf5Files, DsecUncompressed) { FuzzHdf5(*dir_ / "raw/events/left/events.h5", false, 640, 480, Seed() + 1, 120 * Scale()); }
TEST_F(FuzzHdf5Files, Mvsec) { FuzzHdf5(*dir_ / "mvsec/x_data.hdf5", true, 346, 260, Seed() + 2, 120 * Scale()); }

}  // namespace
}  // namespace the_sean
