// Parameter tables bound to structs and plugin parameter tables: reading follows the spec error
// contract (pointer, value, rule, "did you mean"); defaults are the struct's.
#include "runner/bound_params.h"

#include <gtest/gtest.h>

#include <array>

namespace mcb {
namespace {

enum class Mode { kA, kB };
struct Params {
  double rate = 0.5;
  int count = 3;
  bool on = true;
  Mode mode = Mode::kB;
  std::array<double, 2> init_sigma{0.1, 0.2};
};

BoundTable<Params> Table() {
  BoundTable<Params> t;
  t.Double("rate", [](Params& p) -> double& { return p.rate; }, 0, 1, "1/s", "a rate");
  t.Int<int>("count", [](Params& p) -> int& { return p.count; }, 1, 10, "", "a count");
  t.Bool("on", [](Params& p) -> bool& { return p.on; }, "a switch");
  t.Enum<Mode>("mode", [](Params& p) -> Mode& { return p.mode; }, {{"a", Mode::kA}, {"b", Mode::kB}},
               "a mode");
  t.DoubleArray<2>("init.sigma", [](Params& p) -> std::array<double, 2>& { return p.init_sigma; },
                   0, 5, "m", "nested");
  return t;
}

TEST(BoundTable, DescribeTakesDefaultsFromTheStruct) {
  const ParamTable d = Table().Describe(Params{});
  ASSERT_EQ(d.size(), 5U);
  EXPECT_EQ(DefaultText(d[0]), "0.5");
  EXPECT_EQ(DefaultText(d[1]), "3");
  EXPECT_EQ(DefaultText(d[2]), "true");
  EXPECT_EQ(DefaultText(d[3]), "\"b\"");
  EXPECT_EQ(DefaultText(d[4]), "[0.1, 0.2]");
}

TEST(BoundTable, ReadsGivenFieldsAndKeepsDefaultsForTheRest) {
  Params p;
  const auto j = nlohmann::json::parse(R"({"type": "x", "rate": 0.25, "mode": "a",
                                           "init": {"sigma": [1, 2]}})");
  ASSERT_FALSE(Table().Read(j, "/filter", &p).has_value());
  EXPECT_EQ(p.rate, 0.25);
  EXPECT_EQ(p.count, 3);
  EXPECT_EQ(p.mode, Mode::kA);
  EXPECT_EQ(p.init_sigma[1], 2.0);
}

TEST(BoundTable, OutOfRangeNestedAndUnknownFieldsNameThePointer) {
  Params p;
  auto err = Table().Read(nlohmann::json::parse(R"({"rate": 2})"), "/filter", &p);
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->where, "/filter/rate");
  EXPECT_NE(err->message.find("value 2 is out of range"), std::string::npos) << err->message;
  err = Table().Read(nlohmann::json::parse(R"({"init": {"sigma": [1, 9]}})"), "/filter", &p);
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->where, "/filter/init/sigma/1");
  err = Table().Read(nlohmann::json::parse(R"({"init": {"sigmx": [1, 1]}})"), "/filter", &p);
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->where, "/filter/init/sigmx");
  EXPECT_NE(err->message.find("did you mean \"sigma\""), std::string::npos) << err->message;
  err = Table().Read(nlohmann::json::parse(R"({"mode": "c"})"), "/filter", &p);
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->where, "/filter/mode");
  EXPECT_NE(err->message.find("expected one of \"a\", \"b\""), std::string::npos) << err->message;
}

ParamTable PluginTable() {
  ParamTable t(4);
  t[0] = ParamDef{"alpha", ParamType::kDouble, 0.5, 0, 1, 0, {}, "", "gain"};
  t[1] = ParamDef{"steps", ParamType::kInt, 3.0, 1, 9, 0, {}, "", "steps"};
  t[2] = ParamDef{"on", ParamType::kBool, true, 0, 1, 0, {}, "", "switch"};
  t[3] = ParamDef{"sensor", ParamType::kEnum, std::string("ir3"), 0, 0, 0, {"sonar1", "ir3"}, "",
                  "sensor"};
  return t;
}

TEST(PluginParams, DefaultsAreInTableOrderWithEnumsAsIndicesAndBoolsAsZeroOne) {
  EXPECT_EQ(PluginDefaults(PluginTable()), (std::vector<double>{0.5, 3.0, 1.0, 1.0}));
}

TEST(PluginParams, ReadsValuesAndRejectsBadOnesByName) {
  std::vector<double> v;
  auto j = nlohmann::json::parse(R"({"steps": 7, "on": false, "sensor": "sonar1"})");
  FieldReader r(j, "/filter");
  ReadPluginParams(r, PluginTable(), &v);
  EXPECT_FALSE(r.Finish().has_value());
  EXPECT_EQ(v, (std::vector<double>{0.5, 7.0, 0.0, 0.0}));

  auto bad = nlohmann::json::parse(R"({"steps": 2.5})");
  FieldReader r2(bad, "/filter");
  ReadPluginParams(r2, PluginTable(), &v);
  auto err = r2.Finish();
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->where, "/filter/steps");

  auto typo = nlohmann::json::parse(R"({"sensr": "ir3"})");
  FieldReader r3(typo, "/filter");
  ReadPluginParams(r3, PluginTable(), &v);
  err = r3.Finish();
  ASSERT_TRUE(err.has_value());
  EXPECT_NE(err->message.find("did you mean \"sensor\""), std::string::npos) << err->message;
}

}  // namespace
}  // namespace mcb
