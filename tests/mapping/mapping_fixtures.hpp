#pragma once
// Analytic stereo "time surfaces" for mapping tests: a smooth texture T(x, y) in 0..255 seen by
// an ideal rectified pair. A fronto-parallel plane at disparity d gives left(x, y) = T(x, y) and
// right(x, y) = T(x + d, y).

#include <opencv2/core.hpp>

#include <cmath>

namespace the_sean::testing {

/// 48 plane waves with pseudo-random directions, wavelengths 9-40 px and phases (fixed
/// constants): smooth, aperiodic over the search range, ZNCC-unique over 15x7 patches.
inline double Texture(double x, double y) {
  double v = 0.0;
  for (int i = 0; i < 48; ++i) {
    const double a = 2.399963 * i;                   // golden-angle directions
    const double k = 0.16 + 0.54 * std::fmod(0.618034 * (i + 1), 1.0);  // rad / px
    const double ph = 6.283185 * std::fmod(0.754877 * (i + 3), 1.0);
    v += std::sin(k * (std::cos(a) * x + std::sin(a) * y) + ph);
  }
  return std::min(255.0, std::max(1.0, 128.0 + 18.0 * v));
}

/// 8-bit image of T(x + shift(x, y), y).
template <typename Shift>
cv::Mat RenderShiftedBy(int width, int height, Shift shift) {
  cv::Mat img(height, width, CV_8U);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      img.at<uint8_t>(y, x) = static_cast<uint8_t>(std::lround(Texture(x + shift(x, y), y)));
    }
  }
  return img;
}

inline cv::Mat RenderShifted(int width, int height, double shift) {
  return RenderShiftedBy(width, height, [shift](int, int) { return shift; });
}

}  // namespace the_sean::testing
