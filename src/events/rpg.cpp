// RPG text events (our documented layout, README "Dataset layouts"): one event per line
// "t x y p" -- t seconds as decimal text (converted digit-exact to ns), x y integer pixels,
// p 0 or 1 -- fields separated by blanks, '#' comment lines and blank lines allowed, '\r\n' ok.

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>

#include "formats.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/parse.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean::internal {
namespace {

constexpr std::size_t kBlockBytes = std::size_t{1} << 20;
constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;

inline bool IsBlank(char c) { return c == ' ' || c == '\t'; }

/// Decimal integer field at [p, e): plain digits are parsed inline (the common case); anything
/// else (sign, > 18 digits) goes through std::from_chars, so the accepted syntax is exactly
/// from_chars' for int64. Returns the end of the number or nullptr.
inline const char* ParseIntField(const char* p, const char* e, int64_t* v) {
  int64_t x = 0;
  const char* q = p;
  while (q < e && q - p < 18 && static_cast<unsigned>(*q - '0') < 10u) {
    x = x * 10 + (*q - '0');
    ++q;
  }
  if (q > p && (q == e || static_cast<unsigned>(*q - '0') >= 10u)) {
    *v = x;
    return q;
  }
  return ParseInt(p, e, v);
}

/// Printable excerpt of a line for messages (at most 60 chars, control bytes escaped).
std::string Excerpt(const char* b, const char* e) {
  std::string s;
  for (const char* p = b; p < e && s.size() < 60; ++p) {
    const unsigned char c = static_cast<unsigned char>(*p);
    if (c >= 0x20 && c < 0x7f && c != '\'') {
      s += static_cast<char>(c);
    } else {
      s += fmt::format("\\x{:02x}", c);
    }
  }
  if (e - b > 60) s += "...";
  return s;
}

class FileCloser {
 public:
  explicit FileCloser(std::FILE* f = nullptr) : f_(f) {}
  ~FileCloser() {
    if (f_ != nullptr) std::fclose(f_);
  }
  FileCloser(const FileCloser&) = delete;
  FileCloser& operator=(const FileCloser&) = delete;
  std::FILE* get() const { return f_; }

 private:
  std::FILE* f_;
};

class RpgStream final : public CameraStream {
 public:
  RpgStream(const std::string& path, int width, int height, std::size_t read_chunk)
      : path_(path), width_(width), height_(height), read_chunk_(std::max<std::size_t>(1, read_chunk)),
        parser_(path, width, height), file_(std::fopen(path.c_str(), "rb")) {
    if (file_.get() == nullptr) TSB_THROW(IoError, "{}: cannot open events file", path);
    buf_.resize(kBlockBytes);
  }

  bool Next(std::size_t max_events, EventArray* out) override {
    const std::size_t want = std::min(max_events, read_chunk_);
    const std::size_t old = out->size();
    out->reserve(old + want);
    for (;;) {
      const char* b = buf_.data() + head_;
      const char* e = buf_.data() + tail_;
      const char* r = parser_.Parse(b, e, eof_, want - (out->size() - old), out);
      head_ += static_cast<std::size_t>(r - b);
      if (skip_before_ns_ != std::numeric_limits<int64_t>::min() && out->size() > old) {
        const auto first = out->t_ns.begin() + static_cast<std::ptrdiff_t>(old);
        const std::size_t k = static_cast<std::size_t>(std::lower_bound(first, out->t_ns.end(), skip_before_ns_) - first);
        if (k > 0) EraseRange(out, old, old + k);
        if (out->size() > old) skip_before_ns_ = std::numeric_limits<int64_t>::min();
      }
      if (out->size() - old >= want) return true;
      if (head_ == tail_ && eof_) return out->size() > old;
      if (r == b || head_ == tail_) Fill();  // need more text for the next complete line
    }
  }

  void SeekTo(int64_t t_ns) override { skip_before_ns_ = t_ns; }

  const StreamInfo& info() const override {
    if (!info_ready_) {
      Scan();
      info_ready_ = true;
    }
    return info_;
  }

 private:
  /// Moves the unparsed rest to the front and reads the next block.
  void Fill() {
    if (eof_) return;
    const std::size_t rest = tail_ - head_;
    if (head_ > 0) {
      std::memmove(buf_.data(), buf_.data() + head_, rest);
      head_ = 0;
      tail_ = rest;
    }
    if (tail_ == buf_.size()) {
      if (buf_.size() >= kMaxLineBytes + kBlockBytes) {
        TSB_THROW(DataError, "{}:{}: line longer than {} bytes (not an events text file?)", path_, parser_.line() + 1,
                  kMaxLineBytes);
      }
      buf_.resize(buf_.size() + kBlockBytes);
    }
    const std::size_t got = std::fread(buf_.data() + tail_, 1, buf_.size() - tail_, file_.get());
    if (got == 0) {
      if (std::ferror(file_.get())) TSB_THROW(IoError, "{}: read error after line {}", path_, parser_.line());
      eof_ = true;
    }
    tail_ += got;
  }

  static void EraseRange(EventArray* e, std::size_t b, std::size_t end) {
    auto erase = [&](auto& v) {
      v.erase(v.begin() + static_cast<std::ptrdiff_t>(b), v.begin() + static_cast<std::ptrdiff_t>(end));
    };
    erase(e->x);
    erase(e->y);
    erase(e->t_ns);
    erase(e->p);
  }

  /// Counts event lines (not blank, not '#') and parses the stamps of the first and last one.
  void Scan() const {
    FileCloser f(std::fopen(path_.c_str(), "rb"));
    if (f.get() == nullptr) TSB_THROW(IoError, "{}: cannot open events file", path_);
    std::vector<char> block(kBlockBytes);
    std::string carry;  // partial line from the previous block
    int64_t line = 0, count = 0, last_line = 0;
    std::string last;                                // text of the last event line seen so far
    const char* last_b = nullptr, *last_e = nullptr;  // ... or its position in the current block
    auto handle = [&](const char* b, const char* e, bool in_block) {
      ++line;
      if (e > b && e[-1] == '\r') --e;
      while (b < e && IsBlank(*b)) ++b;
      if (b == e || *b == '#') return;
      if (count == 0) info_.t_begin_ns = ParseStamp(b, e, line);
      ++count;
      last_line = line;
      if (in_block) {
        last_b = b;
        last_e = e;
      } else {
        last.assign(b, e);
        last_b = last_e = nullptr;
      }
    };
    for (;;) {
      const std::size_t got = std::fread(block.data(), 1, block.size(), f.get());
      if (got == 0) break;
      const char* p = block.data();
      const char* end = p + got;
      while (p < end) {
        const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
        if (nl == nullptr) {
          carry.append(p, end);
          TSB_ENSURE(carry.size() <= kMaxLineBytes, DataError, "{}:{}: line longer than {} bytes", path_, line + 1,
                     kMaxLineBytes);
          break;
        }
        if (!carry.empty()) {
          carry.append(p, nl);
          handle(carry.data(), carry.data() + carry.size(), false);
          carry.clear();
        } else {
          handle(p, nl, true);
        }
        p = nl + 1;
      }
      if (last_b != nullptr) {  // the block is about to be overwritten
        last.assign(last_b, last_e);
        last_b = last_e = nullptr;
      }
    }
    if (std::ferror(f.get())) TSB_THROW(IoError, "{}: read error", path_);
    if (!carry.empty()) handle(carry.data(), carry.data() + carry.size(), false);
    info_.num_events = count;
    if (count > 0) info_.t_end_ns = ParseStamp(last.data(), last.data() + last.size(), last_line);
    // The full ordering check runs while streaming; a last stamp before the first one is caught here
    // already, so that a window computed from [t_begin, t_end] never hides it.
    TSB_ENSURE(count == 0 || info_.t_end_ns >= info_.t_begin_ns, DataError,
               "{}:{}: timestamp goes backwards (last event at {:.9f} s is before the first at {:.9f} s)", path_,
               last_line, NsToSec(info_.t_end_ns), NsToSec(info_.t_begin_ns));
  }

  int64_t ParseStamp(const char* b, const char* e, int64_t line) const {
    int64_t t = 0;
    const char* r = ParseSecondsToNs(b, e, &t);
    if (r == nullptr || (r < e && !IsBlank(*r))) {
      TSB_THROW(DataError, "{}:{}: malformed event line '{}': field 1 (t) is not a decimal number of seconds", path_,
                line, Excerpt(b, e));
    }
    return t;
  }

  std::string path_;
  int width_, height_;
  std::size_t read_chunk_;
  RpgTextParser parser_;
  FileCloser file_;
  std::vector<char> buf_;
  std::size_t head_ = 0, tail_ = 0;
  bool eof_ = false;
  int64_t skip_before_ns_ = std::numeric_limits<int64_t>::min();
  mutable StreamInfo info_;
  mutable bool info_ready_ = false;
};

}  // namespace

void RpgTextParser::Malformed(const char* line_begin, const char* line_end, const char* what) const {
  TSB_THROW(DataError, "{}:{}: malformed event line '{}': {} (expected 't x y p': t seconds, x y integer pixels, p 0 or 1)",
            name_, line_, Excerpt(line_begin, line_end), what);
}

const char* RpgTextParser::Parse(const char* begin, const char* end, bool final, std::size_t max_events,
                                 EventArray* out) {
  const char* p = begin;
  std::size_t added = 0;
  while (added < max_events && p < end) {
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (nl == nullptr && !final) break;
    const char* le = nl != nullptr ? nl : end;
    const char* next = nl != nullptr ? nl + 1 : end;
    ++line_;
    const char* e = le;
    if (e > p && e[-1] == '\r') --e;
    const char* q = p;
    while (q < e && IsBlank(*q)) ++q;
    if (q == e || *q == '#') {
      p = next;
      continue;
    }
    int64_t t = 0, x = 0, y = 0, pol = 0;
    const char* r = ParseSecondsToNs(q, e, &t);
    if (r == nullptr || (r < e && !IsBlank(*r))) Malformed(p, e, "field 1 (t) is not a decimal number of seconds");
    q = r;
    int64_t* ints[3] = {&x, &y, &pol};
    static const char* const kNames[3] = {"field 2 (x) is missing or not an integer",
                                          "field 3 (y) is missing or not an integer",
                                          "field 4 (p) is missing or not an integer"};
    for (int k = 0; k < 3; ++k) {
      if (q == e || !IsBlank(*q)) Malformed(p, e, kNames[k]);
      while (q < e && IsBlank(*q)) ++q;
      r = q < e ? ParseIntField(q, e, ints[k]) : nullptr;
      if (r == nullptr || (r < e && !IsBlank(*r))) Malformed(p, e, kNames[k]);
      q = r;
    }
    while (q < e && IsBlank(*q)) ++q;
    if (q != e) Malformed(p, e, "extra fields after p");
    if (x < 0 || x >= width_ || y < 0 || y >= height_) {
      TSB_THROW(DataError, "{}:{}: pixel ({}, {}) is outside the {}x{} sensor", name_, line_, x, y, width_, height_);
    }
    if (pol != 0 && pol != 1) TSB_THROW(DataError, "{}:{}: polarity {} is not 0 or 1", name_, line_, pol);
    if (have_prev_ && t < prev_t_) {
      TSB_THROW(DataError, "{}:{}: timestamp goes backwards ({} s after {} s)", name_, line_,
                FormatStampSec(t), FormatStampSec(prev_t_));
    }
    prev_t_ = t;
    have_prev_ = true;
    out->push_back(static_cast<uint16_t>(x), static_cast<uint16_t>(y), t, static_cast<uint8_t>(pol));
    ++added;
    p = next;
  }
  return p;
}

std::unique_ptr<CameraStream> OpenRpgStream(const std::string& events_txt, int width, int height,
                                            std::size_t read_chunk_events) {
  return std::make_unique<RpgStream>(events_txt, width, height, read_chunk_events);
}

}  // namespace the_sean::internal
