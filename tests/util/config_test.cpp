#include "the_sean/util/config.hpp"

#include <gtest/gtest.h>

namespace the_sean {
namespace {

enum class Color { kRed, kBlue };
const EnumNames<Color>& ColorNames() {
  static const EnumNames<Color> n = {{Color::kRed, "red"}, {Color::kBlue, "blue"}};
  return n;
}

struct Inner {
  static constexpr bool kIsOptions = true;
  double rate_hz = 20.0;
  std::vector<double> values = {1.0, 2.5};
  template <class V>
  void Visit(V& v) {
    v("rate_hz", rate_hz);
    v("values", values);
  }
  void Check(const std::string& path) const { TSB_CHECK_GT(path, rate_hz, 0.0); }
};

struct Outer {
  static constexpr bool kIsOptions = true;
  int count = 3;
  bool flag = false;
  std::string name = "x";
  Color color = Color::kRed;
  Inner inner;
  template <class V>
  void Visit(V& v) {
    v("count", count);
    v("flag", flag);
    v("name", name);
    v.Enum("color", color, ColorNames());
    v("inner", inner);
  }
  void Check(const std::string& path) const { TSB_CHECK_GE(path, count, 0); }
};

std::string ErrorOf(const std::string& yaml) {
  Outer o;
  try {
    LoadOptions(YAML::Load(yaml), &o);
    CheckOptions(o);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsAndOverlay) {
  Outer o;
  LoadOptions(YAML::Load("count: 7\ninner: {rate_hz: 5.5}\ncolor: blue\n"), &o);
  EXPECT_EQ(o.count, 7);
  EXPECT_DOUBLE_EQ(o.inner.rate_hz, 5.5);
  EXPECT_EQ(o.inner.values.size(), 2u);  // untouched default
  EXPECT_EQ(o.color, Color::kBlue);
  EXPECT_FALSE(o.flag);
}

TEST(Config, UnknownKeyNamesPathAndAllowedKeys) {
  const std::string e = ErrorOf("inner: {rate: 3}\n");
  EXPECT_NE(e.find("inner.rate"), std::string::npos) << e;
  EXPECT_NE(e.find("rate_hz"), std::string::npos) << e;
  EXPECT_NE(ErrorOf("colour: red\n").find("'colour'"), std::string::npos);
}

TEST(Config, WrongTypesAreErrors) {
  EXPECT_NE(ErrorOf("count: 1.5\n").find("count"), std::string::npos);
  EXPECT_NE(ErrorOf("count: abc\n").find("expected an integer"), std::string::npos);
  EXPECT_NE(ErrorOf("flag: maybe\n").find("true or false"), std::string::npos);
  EXPECT_NE(ErrorOf("inner: {values: 3}\n").find("list"), std::string::npos);
  EXPECT_NE(ErrorOf("inner: 5\n").find("mapping"), std::string::npos);
}

TEST(Config, NonFiniteNumbersAreTypeErrors) {
  // inf passes a check such as `rate_hz > 0`; neither it nor NaN is a meaningful option value.
  for (const char* v : {"inf", ".inf", "-inf", "nan", ".nan", "1e400"}) {
    const std::string e = ErrorOf(std::string("inner: {rate_hz: ") + v + "}\n");
    EXPECT_NE(e.find("inner.rate_hz"), std::string::npos) << v << ": " << e;
    EXPECT_NE(e.find("expected a finite number"), std::string::npos) << v << ": " << e;
  }
  EXPECT_NE(ErrorOf("inner: {values: [1, nan]}\n").find("inner.values[1]"), std::string::npos);
  EXPECT_EQ(ErrorOf("inner: {rate_hz: 1e300}\n"), "");
}

TEST(Config, EnumListsAllowedValues) {
  const std::string e = ErrorOf("color: green\n");
  EXPECT_NE(e.find("color"), std::string::npos) << e;
  EXPECT_NE(e.find("red|blue"), std::string::npos) << e;
}

TEST(Config, CheckNamesFieldValueAndRule) {
  const std::string e = ErrorOf("inner: {rate_hz: -2}\n");
  EXPECT_NE(e.find("inner.rate_hz = -2"), std::string::npos) << e;
  EXPECT_NE(e.find("> 0"), std::string::npos) << e;
}

TEST(Config, SaveRoundTripsExactly) {
  Outer o;
  o.count = 11;
  o.inner.rate_hz = 0.1;
  o.inner.values = {1.0 / 3.0, 1e-300};
  o.name = "a: b";
  o.color = Color::kBlue;
  const std::string text = OptionsToYaml(o);
  Outer back;
  LoadOptions(YAML::Load(text), &back);
  EXPECT_EQ(back.count, 11);
  EXPECT_EQ(back.inner.rate_hz, 0.1);
  EXPECT_EQ(back.inner.values[0], 1.0 / 3.0);
  EXPECT_EQ(back.inner.values[1], 1e-300);
  EXPECT_EQ(back.name, "a: b");
  EXPECT_EQ(back.color, Color::kBlue);
}

}  // namespace
}  // namespace the_sean
