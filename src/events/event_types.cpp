#include "the_sean/events/event_types.hpp"

#include <algorithm>

namespace the_sean {

void EventArray::Append(const EventArray& o, std::size_t begin, std::size_t end) {
  if (end <= begin) return;
  const bool rect = o.rectified() && (rectified() || empty());
  x.insert(x.end(), o.x.begin() + begin, o.x.begin() + end);
  y.insert(y.end(), o.y.begin() + begin, o.y.begin() + end);
  t_ns.insert(t_ns.end(), o.t_ns.begin() + begin, o.t_ns.begin() + end);
  p.insert(p.end(), o.p.begin() + begin, o.p.begin() + end);
  if (rect) {
    xr.insert(xr.end(), o.xr.begin() + begin, o.xr.begin() + end);
    yr.insert(yr.end(), o.yr.begin() + begin, o.yr.begin() + end);
  } else {
    xr.clear();
    yr.clear();
  }
}

void EventArray::EraseFront(std::size_t n) {
  n = std::min(n, size());
  if (n == 0) return;
  x.erase(x.begin(), x.begin() + n);
  y.erase(y.begin(), y.begin() + n);
  t_ns.erase(t_ns.begin(), t_ns.begin() + n);
  p.erase(p.begin(), p.begin() + n);
  if (!xr.empty()) {
    xr.erase(xr.begin(), xr.begin() + n);
    yr.erase(yr.begin(), yr.begin() + n);
  }
}

std::size_t EventArray::LowerBound(int64_t t) const {
  return static_cast<std::size_t>(std::lower_bound(t_ns.begin(), t_ns.end(), t) - t_ns.begin());
}

}  // namespace the_sean
