#include "the_sean/mapping/event_selection.hpp"

#include <gtest/gtest.h>

namespace the_sean {
namespace {

// Identity rectification of a w x h sensor.
RectificationMaps IdentityMaps(int w, int h) {
  RectificationMaps m;
  m.raw_width = m.rect_width = w;
  m.raw_height = m.rect_height = h;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      m.raw_to_rect_x.push_back(static_cast<float>(x));
      m.raw_to_rect_y.push_back(static_cast<float>(y));
    }
  }
  return m;
}

TEST(ContourSampling, SortsByCountOrByKey) {
  // One cell; 10 pixels with count 5 (old: key 10) in row 2, 10 pixels with count 1 (recent:
  // key 200) in row 6. A budget of 4 points takes the 4 highest-count pixels (ESVO2), or with the
  // key the 4 most recent ones (aa_sort_recency).
  const int W = 20, H = 8;
  cv::Mat count = cv::Mat::zeros(H, W, CV_8U), key = cv::Mat::zeros(H, W, CV_8U);
  for (int x = 0; x < 10; ++x) {
    count.at<uint8_t>(2, x) = 5;
    key.at<uint8_t>(2, x) = 10;
    count.at<uint8_t>(6, x + 5) = 1;
    key.at<uint8_t>(6, x + 5) = 200;
  }
  const RectificationMaps maps = IdentityMaps(W, H);
  const std::vector<MappingEvent> by_count = SampleContourPoints(count, 1, 1, 4, 7, maps, 123);
  const std::vector<MappingEvent> by_key = SampleContourPoints(count, 1, 1, 4, 7, maps, 123, &key);
  ASSERT_EQ(by_count.size(), 4u);
  ASSERT_EQ(by_key.size(), 4u);
  for (const MappingEvent& e : by_count) {
    EXPECT_EQ(e.y, 2);
    EXPECT_EQ(e.t_ns, 123);
    EXPECT_FLOAT_EQ(e.xr, e.x);
  }
  for (const MappingEvent& e : by_key) {
    EXPECT_EQ(e.y, 6);
    EXPECT_GE(e.x, 5);
  }
  // Only pixels with count > 0 are candidates, whatever the key says.
  key.at<uint8_t>(0, 0) = 255;
  for (const MappingEvent& e : SampleContourPoints(count, 1, 1, 4, 7, maps, 123, &key)) EXPECT_NE(e.y, 0);
}

}  // namespace
}  // namespace the_sean
