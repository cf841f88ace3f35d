#include "sim/scenario.h"

#include <variant>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/io/json_util.h"

namespace mocap::sim {
namespace {

std::string ErrorOf(const nlohmann::json& j) {
  try {
    ScenarioFromJson(j, "s.json", "");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, EveryBuiltinParsesAndTheDefaultIsTheFiveTakeSession) {
  for (const std::string& name : BuiltinScenarioNames()) {
    const Scenario s = BuiltinScenario(name);
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.takes.empty()) << name;
    EXPECT_FALSE(BuiltinScenarioSummary(name).empty());
  }
  const Scenario s = BuiltinScenario("walk-two-speeds");
  ASSERT_EQ(s.takes.size(), 4u);
  EXPECT_EQ(s.takes[0].name, "static");
  EXPECT_EQ(s.takes[1].name, "rom");
  EXPECT_EQ(s.takes[2].name, "walk_fast");
  EXPECT_EQ(s.takes[3].name, "walk_slow");
  const auto& walk_fast = std::get<WalkOptions>(s.takes[2].motion.parameters);
  const auto& walk_slow = std::get<WalkOptions>(s.takes[3].motion.parameters);
  EXPECT_EQ(walk_fast.num_steps, 5);
  EXPECT_EQ(walk_slow.num_steps, 5);
  EXPECT_GT(walk_fast.speed_m_s, walk_slow.speed_m_s);
  EXPECT_STREQ(s.takes[1].motion.TypeName(), "rom");
  EXPECT_TRUE(s.wand_enabled && s.lframe_enabled);
  EXPECT_EQ(s.rig.num_cameras, 12);
  EXPECT_EQ(s.frame_rate_hz, 120);
  EXPECT_EQ(s.subject.segment_length_variation, 0.1);
  EXPECT_EQ(s.subject.marker_offset_variation_m, 0.02);
  const Scenario gym = BuiltinScenario("gymnastics");
  const auto& parts = std::get<SequenceSpec>(gym.takes[1].motion.parameters).parts;
  ASSERT_EQ(parts.size(), 4u);
  EXPECT_EQ(std::get<JumpingJacksOptions>(parts[0].parameters).count, 2);
  EXPECT_EQ(std::get<StepsInPlaceOptions>(parts[1].parameters).count, 10);
  EXPECT_EQ(std::get<SquatsOptions>(parts[2].parameters).count, 2);
  EXPECT_EQ(std::get<KneeToElbowOptions>(parts[3].parameters).count, 4);
}

TEST(Scenario, ResolvedDocumentReadsBackToTheSameScenario) {
  for (const std::string& name : BuiltinScenarioNames()) {
    const nlohmann::json resolved = ScenarioToJson(BuiltinScenario(name));
    EXPECT_EQ(ScenarioToJson(ScenarioFromJson(resolved, "resolved", "")), resolved) << name;
  }
}

TEST(Scenario, UnknownScenarioNameIsAUsageErrorListingTheBuiltins) {
  try {
    BuiltinScenario("walk-three-speeds");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown scenario 'walk-three-speeds'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("gymnastics"), std::string::npos);
  }
}

TEST(Scenario, BadDocumentsNameThePlace) {
  using nlohmann::json;
  EXPECT_NE(
      ErrorOf({{"takes", {{{"name", "a"}, {"motion", {{"type", "wlak"}}}}}}}).find("takes[0].motion.type"),
      std::string::npos);
  // A parameter of another motion type is an unknown key of this one.
  EXPECT_NE(ErrorOf({{"takes", {{{"name", "a"}, {"motion", {{"type", "hops"}, {"num_steps", 2}}}}}}})
                .find("takes[0].motion.num_steps: unknown key"),
            std::string::npos);
  // Sequences hold procedural motions only.
  EXPECT_NE(
      ErrorOf({{"takes",
                {{{"name", "a"},
                  {"motion", {{"type", "sequence"}, {"parts", {{{"type", "file"}, {"path", "x.bvh"}}}}}}}}}})
          .find("takes[0].motion.parts[0].type: sequence parts must be procedural"),
      std::string::npos);
  EXPECT_NE(ErrorOf({{"observation", {{"noise_pix", 1}}}}).find("observation.noise_pix: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"seed", "one"}}).find("seed"), std::string::npos);
  EXPECT_NE(
      ErrorOf({{"takes", {{{"name", "b"}, {"motion", {{"type", "warp"}, {"of", "a"}}}}}}}).find("motion.of"),
      std::string::npos);
  EXPECT_NE(ErrorOf({{"takes", {{{"name", "a"}}, {{"name", "a"}}}}}).find("duplicate take name"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"takes", {{{"name", "../x"}}}}}).find("plain folder names"), std::string::npos);
  EXPECT_NE(ErrorOf({{"format", "mocap-rig/1"}}).find("format"), std::string::npos);
  EXPECT_EQ(ErrorOf({{"takes", {{{"name", "a"}, {"motion", {{"type", "walk"}, {"speed_m_s", 1.1}}}}}}}), "");
}

TEST(Scenario, ResolvePathFindsProjectDataAndReportsMisses) {
  EXPECT_NO_THROW(ResolvePath("data/models/fullbody.json", "", "model"));
  try {
    ResolvePath("data/models/nobody.json", "", "subject.model");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot find 'data/models/nobody.json'"), std::string::npos);
  }
}

}  // namespace
}  // namespace mocap::sim
