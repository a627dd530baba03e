#include "the_sean/util/parse.hpp"

#include <gtest/gtest.h>

namespace the_sean {
namespace {

TEST(Parse, SecondsToNsIsDigitExact) {
  int64_t t = 0;
  ASSERT_TRUE(ParseSecondsToNs("1518196269.772422", &t));
  EXPECT_EQ(t, 1518196269772422000LL);
  ASSERT_TRUE(ParseSecondsToNs("1504645177.500200033", &t));
  EXPECT_EQ(t, 1504645177500200033LL);
  ASSERT_TRUE(ParseSecondsToNs("36472.354460000", &t));
  EXPECT_EQ(t, 36472354460000LL);
  ASSERT_TRUE(ParseSecondsToNs("-0.5", &t));
  EXPECT_EQ(t, -500000000LL);
  ASSERT_TRUE(ParseSecondsToNs("12", &t));
  EXPECT_EQ(t, 12000000000LL);
  ASSERT_TRUE(ParseSecondsToNs("0.0000000015", &t));  // rounds half up at the 10th decimal
  EXPECT_EQ(t, 2);
  ASSERT_TRUE(ParseSecondsToNs("1.5e3", &t));
  EXPECT_EQ(t, 1500000000000LL);
}

TEST(Parse, RejectsGarbage) {
  int64_t t = 0;
  EXPECT_FALSE(ParseSecondsToNs("", &t));
  EXPECT_FALSE(ParseSecondsToNs("abc", &t));
  EXPECT_FALSE(ParseSecondsToNs("1.2.3", &t));
  EXPECT_FALSE(ParseSecondsToNs(".", &t));
  EXPECT_FALSE(ParseSecondsToNs("99999999999999999999", &t));
  double d = 0;
  EXPECT_FALSE(ParseDouble("1,5", &d));
  EXPECT_TRUE(ParseDouble("-1.25e-3", &d));
  EXPECT_DOUBLE_EQ(d, -1.25e-3);
}

}  // namespace
}  // namespace the_sean
