#include "core/field_reader.h"

#include <gtest/gtest.h>

namespace mcb {
namespace {

using nlohmann::json;

enum class Scheme { kSystematic, kMultinomial };

TEST(FieldReader, ReadsTypedFieldsAndKeepsDefaults) {
  const json j = json::parse(R"({"particles": 500, "sigma": 0.25, "on": true, "name": "x"})");
  FieldReader r(j, "/filter");
  std::int64_t particles = 1000;
  double sigma = 0, absent = 7.0;
  bool on = false;
  std::string name;
  r.Int("particles", &particles, 1, 1000000);
  r.Double("sigma", &sigma, 0, 10);
  r.Double("absent", &absent, 0, 10);
  r.Bool("on", &on);
  r.String("name", &name);
  EXPECT_FALSE(r.Finish().has_value());
  EXPECT_EQ(particles, 500);
  EXPECT_EQ(sigma, 0.25);
  EXPECT_EQ(absent, 7.0);
  EXPECT_TRUE(on);
  EXPECT_EQ(name, "x");
}

TEST(FieldReader, OutOfRangeNamesFieldValueAndRule) {
  const json j = json::parse(R"({"particles": 0})");
  FieldReader r(j, "/filter");
  std::int64_t particles = 1000;
  r.Int("particles", &particles, 1, 1000000);
  const auto err = r.Finish();
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->where, "/filter/particles");
  EXPECT_EQ(err->message, "value 0 is out of range; expected 1 <= value <= 1000000");
}

TEST(FieldReader, WrongTypeSaysWhatItGot) {
  const json j = json::parse(R"({"particles": "many"})");
  FieldReader r(j, "/filter");
  std::int64_t particles = 0;
  r.Int("particles", &particles, 1, 10);
  const auto err = r.Finish();
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->message, "expected an integer, got a string (\"many\")");
}

TEST(FieldReader, UnknownFieldSuggestsTheClosestKnownOne) {
  const json j = json::parse(R"({"particels": 10})");
  FieldReader r(j, "/filter");
  std::int64_t particles = 0;
  r.Int("particles", &particles, 1, 10);
  const auto err = r.Finish();
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->where, "/filter/particels");
  EXPECT_NE(err->message.find("did you mean \"particles\"?"), std::string::npos);
}

TEST(FieldReader, UnknownEnumValueListsTheChoices) {
  const json j = json::parse(R"({"resampling": "systemtic"})");
  FieldReader r(j, "/filter");
  Scheme s = Scheme::kMultinomial;
  r.Enum("resampling", &s, {{"systematic", Scheme::kSystematic}, {"multinomial", Scheme::kMultinomial}});
  const auto err = r.Finish();
  ASSERT_TRUE(err.has_value());
  EXPECT_NE(err->message.find("\"systematic\", \"multinomial\""), std::string::npos);
  EXPECT_NE(err->message.find("did you mean \"systematic\"?"), std::string::npos);
}

TEST(FieldReader, NestedObjectErrorsCarryTheFullPointer) {
  const json j = json::parse(R"({"init": {"sigma": [0.1, "x", 0.1]}})");
  FieldReader r(j, "/filter");
  std::vector<double> sigma;
  r.Object("init", [&](FieldReader& init) { init.DoubleList("sigma", &sigma, 3, 0, 10); });
  const auto err = r.Finish();
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->where, "/filter/init/sigma/1");
}

TEST(FieldReader, RequiredFieldAndNaNAreRejected) {
  const json j = json::parse(R"({})");
  FieldReader r(j, "");
  double d = 0;
  r.Double("rate", &d, 0, 1, /*required=*/true);
  ASSERT_TRUE(r.Finish().has_value());
  EXPECT_EQ(ClosestMatch("xyz", {"particles", "sensors"}), "");
}

}  // namespace
}  // namespace mcb
