#include "camera_stream.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "the_sean/util/error.hpp"

namespace the_sean::internal {

StereoStreamSource::StereoStreamSource(std::unique_ptr<CameraStream> left, std::unique_ptr<CameraStream> right,
                                       std::shared_ptr<const RectLut> left_lut,
                                       std::shared_ptr<const RectLut> right_lut, std::size_t block_events)
    : block_events_(std::max<std::size_t>(1, block_events)) {
  TSB_ASSERT(left != nullptr && right != nullptr);
  left_.stream = std::move(left);
  right_.stream = std::move(right);
  left_.lut = std::move(left_lut);
  right_.lut = std::move(right_lut);
}

bool StereoStreamSource::Refill(Cam* c) {
  c->buf.clear();
  c->pos = 0;
  if (c->done) return false;
  if (!c->stream->Next(block_events_, &c->buf) || c->buf.empty()) {
    c->done = true;
    c->buf.clear();
    return false;
  }
  if (c->lut != nullptr) ApplyRectLut(*c->lut, &c->buf);
  return true;
}

bool StereoStreamSource::ReadCam(Cam* c, int64_t t_end_ns, EventArray* out) {
  bool appended = false;
  for (;;) {
    if (c->pos >= c->buf.size() && !Refill(c)) break;
    const auto first = c->buf.t_ns.begin() + static_cast<std::ptrdiff_t>(c->pos);
    const std::size_t k = static_cast<std::size_t>(std::lower_bound(first, c->buf.t_ns.end(), t_end_ns) -
                                                   c->buf.t_ns.begin());
    if (k > c->pos) {
      out->Append(c->buf, c->pos, k);
      c->pos = k;
      appended = true;
    }
    if (k < c->buf.size()) break;  // the next event is at or after t_end
  }
  return appended;
}

bool StereoStreamSource::ReadUntil(int64_t t_end_ns, StereoEvents* out) {
  TSB_ASSERT(out != nullptr);
  const bool a = ReadCam(&left_, t_end_ns, &out->left);
  const bool b = ReadCam(&right_, t_end_ns, &out->right);
  const bool exhausted = left_.done && right_.done;
  return a || b || !exhausted;
}

int64_t StereoStreamSource::NextTimeNs() {
  int64_t t = std::numeric_limits<int64_t>::max();
  for (Cam* c : {&left_, &right_}) {
    if (c->pos >= c->buf.size()) Refill(c);
    if (c->pos < c->buf.size()) t = std::min(t, c->buf.t_ns[c->pos]);
  }
  return t;
}

void StereoStreamSource::SeekCam(Cam* c, int64_t t_ns) {
  if (c->pos < c->buf.size()) {
    if (c->buf.t_ns[c->pos] >= t_ns) return;  // nothing pending before t_ns
    if (c->buf.t_ns.back() >= t_ns) {
      c->pos = c->buf.LowerBound(t_ns);
      return;
    }
  }
  c->buf.clear();
  c->pos = 0;
  if (!c->done) c->stream->SeekTo(t_ns);
}

void StereoStreamSource::SeekTo(int64_t t_ns) {
  SeekCam(&left_, t_ns);
  SeekCam(&right_, t_ns);
}

void ApplyRectLut(const RectLut& lut, EventArray* e) {
  const std::size_t n = e->size();
  e->xr.resize(n);
  e->yr.resize(n);
  const uint16_t* x = e->x.data();
  const uint16_t* y = e->y.data();
  const float* lx = lut.x.data();
  const float* ly = lut.y.data();
  float* xr = e->xr.data();
  float* yr = e->yr.data();
  const std::size_t w = static_cast<std::size_t>(lut.width);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t idx = static_cast<std::size_t>(y[i]) * w + x[i];
    xr[i] = lx[idx];
    yr[i] = ly[idx];
  }
}

double NsToDoubleSeconds(int64_t t_ns) {
  const int64_t sec = FloorDiv(t_ns, 1000000000LL);
  const int64_t rem = t_ns - sec * 1000000000LL;
  return static_cast<double>(sec) + static_cast<double>(rem) / 1e9;
}

}  // namespace the_sean::internal
