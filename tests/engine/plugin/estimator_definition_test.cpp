#include "mcb/plugin/estimator_definition.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "runner/bound_params.h"

namespace mcb {
namespace {

mcb_status NoCreate(const mcb_create_args*, void**, mcb_error*) { return MCB_ERROR; }
mcb_status NoStep(void*, const void*, mcb_belief*, mcb_error*) { return MCB_ERROR; }
void NoDestroy(void*) {}

const char* const kChoices[] = {"fast", "slow", nullptr};
const char* const kNoChoices[] = {nullptr};

// A good definition with one parameter of each kind; tests break one thing at a time.
struct Fixture {
  std::vector<mcb_param_def> params{
      {"gain", MCB_PARAM_DOUBLE, 1.0, 0.0, 2.0, "m", "a gain", nullptr},
      {"count", MCB_PARAM_INT, 3.0, 1.0, 10.0, "", "a count", nullptr},
      {"enabled", MCB_PARAM_BOOL, 1.0, 0.0, 0.0, "", "a switch", nullptr},
      {"speed", MCB_PARAM_ENUM, 1.0, 0.0, 0.0, "", "a choice", kChoices},
  };
  mcb_estimator_def def{"my-filter_2", MCB_ROBOT_PLANAR, "doc", nullptr, 0,
                        &NoCreate,     &NoStep,          &NoDestroy};
  Expected<PluginEstimator> Copy() {
    def.params = params.data();
    def.param_count = static_cast<std::uint32_t>(params.size());
    return CopyEstimatorDefinition(def, "/lib/p.so");
  }
  std::string Error() {
    auto e = Copy();
    EXPECT_FALSE(e.ok());
    if (e.ok()) return "";
    EXPECT_EQ(e.error().where, "/lib/p.so");
    EXPECT_EQ(e.error().code, "bad_plugin");
    return e.error().message;
  }
};

TEST(EstimatorDefinition, CopiesAGoodDefinitionIntoAParamTable) {
  Fixture f;
  auto e = f.Copy();
  ASSERT_TRUE(e.ok()) << e.error().message;
  EXPECT_EQ(e->type, "my-filter_2");
  EXPECT_EQ(e->robot, "planar");
  EXPECT_EQ(e->library_path, "/lib/p.so");
  ASSERT_EQ(e->params.size(), 4u);
  EXPECT_EQ(e->params[0].type, ParamType::kDouble);
  EXPECT_EQ(std::get<double>(e->params[0].default_value), 1.0);
  EXPECT_EQ(e->params[0].unit, "m");
  EXPECT_EQ(e->params[1].type, ParamType::kInt);
  EXPECT_EQ(e->params[1].max, 10.0);
  EXPECT_EQ(e->params[2].type, ParamType::kBool);
  EXPECT_EQ(std::get<bool>(e->params[2].default_value), true);
  EXPECT_EQ(e->params[3].type, ParamType::kEnum);
  EXPECT_EQ(e->params[3].enum_values, (std::vector<std::string>{"fast", "slow"}));
  EXPECT_EQ(std::get<std::string>(e->params[3].default_value), "slow");
  EXPECT_EQ(PluginDefaults(e->params), (std::vector<double>{1.0, 3.0, 1.0, 1.0}));
}

TEST(EstimatorDefinition, RejectsABadTypeName) {
  Fixture f;
  f.def.type_name = "Planar UKF";
  EXPECT_NE(f.Error().find("'Planar UKF': type_name must match"), std::string::npos);
  f.def.type_name = "";
  EXPECT_NE(f.Error().find("type_name must match"), std::string::npos);
  f.def.type_name = nullptr;
  EXPECT_NE(f.Error().find("null type_name"), std::string::npos);
}

TEST(EstimatorDefinition, RejectsAnUnknownRobot) {
  Fixture f;
  f.def.robot = 7;
  EXPECT_NE(f.Error().find("robot = 7 is not"), std::string::npos);
}

TEST(EstimatorDefinition, RejectsNullFunctions) {
  Fixture f;
  f.def.step = nullptr;
  EXPECT_NE(f.Error().find("step is null"), std::string::npos);
  f.def.step = &NoStep;
  f.def.create = nullptr;
  EXPECT_NE(f.Error().find("create is null"), std::string::npos);
  f.def.create = &NoCreate;
  f.def.destroy = nullptr;
  EXPECT_NE(f.Error().find("destroy is null"), std::string::npos);
}

TEST(EstimatorDefinition, RejectsBadlyFormedDuplicateAndReservedParameterNames) {
  Fixture f;
  f.params[1].name = "Count";
  EXPECT_NE(f.Error().find("parameter 1 'Count': name must match"), std::string::npos);
  f.params[1].name = "gain";
  EXPECT_NE(f.Error().find("parameter 1 'gain': the name appears twice"), std::string::npos);
  f.params[1].name = "type";
  EXPECT_NE(f.Error().find("'type' is reserved"), std::string::npos);
}

TEST(EstimatorDefinition, RejectsMinAboveMaxAndNamesBoth) {
  Fixture f;
  f.params[0].min_value = 3.0;
  EXPECT_NE(f.Error().find("parameter 0 'gain' (DOUBLE): min_value = 3 > max_value = 2"),
            std::string::npos);
}

TEST(EstimatorDefinition, RejectsADefaultOutsideTheRange) {
  Fixture f;
  f.params[0].default_value = 2.5;
  EXPECT_NE(f.Error().find("default_value = 2.5 is outside [0, 2]"), std::string::npos);
  f.params[0].default_value = std::nan("");
  EXPECT_NE(f.Error().find("default_value = nan is outside"), std::string::npos);
}

TEST(EstimatorDefinition, RejectsNonFiniteBounds) {
  Fixture f;
  f.params[0].max_value = std::numeric_limits<double>::infinity();
  EXPECT_NE(f.Error().find("must be finite"), std::string::npos);
}

TEST(EstimatorDefinition, RejectsAnIntWithANonIntegerDefault) {
  Fixture f;
  f.params[1].default_value = 2.5;
  EXPECT_NE(f.Error().find("INT default_value = 2.5 is not an integer"), std::string::npos);
}

TEST(EstimatorDefinition, RejectsABoolDefaultOtherThanZeroOrOne) {
  Fixture f;
  f.params[2].default_value = 0.5;
  EXPECT_NE(f.Error().find("BOOL default_value = 0.5; must be 0 or 1"), std::string::npos);
}

TEST(EstimatorDefinition, RejectsAnEnumWithNoValuesOrABadDefaultIndex) {
  Fixture f;
  f.params[3].enum_values = kNoChoices;
  EXPECT_NE(f.Error().find("ENUM has no enum_values"), std::string::npos);
  f.params[3].enum_values = nullptr;
  EXPECT_NE(f.Error().find("ENUM has no enum_values"), std::string::npos);
  f.params[3].enum_values = kChoices;
  f.params[3].default_value = 2.0;
  EXPECT_NE(f.Error().find("ENUM default_value = 2 is not an index of its 2 enum_values"),
            std::string::npos);
}

TEST(EstimatorDefinition, RejectsAnUnknownParameterType) {
  Fixture f;
  f.params[0].type = static_cast<mcb_param_type>(9);
  EXPECT_NE(f.Error().find("type = 9 is not DOUBLE"), std::string::npos);
}

}  // namespace
}  // namespace mcb
