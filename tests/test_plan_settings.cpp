// Planner settings: strict JSON mapping and validation with messages naming the bad key.
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "plan/plan_settings.hpp"

namespace ffr {
namespace {

std::string error_of(const PlanSettings& s) {
  try {
    validate(s);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(PlanSettings, DefaultsAreValid) { EXPECT_EQ(error_of(PlanSettings{}), ""); }

TEST(PlanSettings, UnknownPlannerIsNamed) {
  PlanSettings s;
  s.planner.name = "rrtconnectx";
  const std::string message = error_of(s);
  EXPECT_NE(message.find("planner.name"), std::string::npos) << message;
  EXPECT_NE(message.find("rrtconnectx"), std::string::npos) << message;
}

TEST(PlanSettings, UnknownOmplParameterNamesTheKeyAndTheKnownOnes) {
  PlanSettings s;
  s.planner.params["rewire_factr"] = "1.2";
  const std::string message = error_of(s);
  EXPECT_NE(message.find("planner.params.rewire_factr"), std::string::npos) << message;
  EXPECT_NE(message.find("rewire_factor"), std::string::npos) << message;  // the list of known keys
}

TEST(PlanSettings, KnownOmplParameterIsAccepted) {
  PlanSettings s;
  s.planner.params["rewire_factor"] = "1.2";
  EXPECT_EQ(error_of(s), "");
  s.planner.name = "bitstar";
  s.planner.params = {{"samples_per_batch", "200"}};
  EXPECT_EQ(error_of(s), "");
}

TEST(PlanSettings, BadValuesAreNamed) {
  PlanSettings s;
  s.optimizer.algorithm = "LD_NOPE";
  EXPECT_NE(error_of(s).find("optimizer.algorithm"), std::string::npos);
  s = {};
  s.optimizer.algorithm = "LD_LBFGS";  // an NLopt name, but without inequality constraints
  EXPECT_NE(error_of(s).find("takes no inequality constraints"), std::string::npos) << error_of(s);
  s = {};
  s.optimizer.name = "ipopt";
  EXPECT_NE(error_of(s).find("optimizer.name"), std::string::npos);
  s = {};
  s.planner.iterations = 0;
  EXPECT_NE(error_of(s).find("planner.iterations"), std::string::npos);
  s = {};
  s.schedule.arrival_speed = 0.9;  // above the cruise speed
  EXPECT_NE(error_of(s).find("schedule.arrival_speed"), std::string::npos);
}

TEST(PlanSettings, JsonRoundTripsAndIsStrict) {
  PlanSettings s;
  s.planner.iterations = 321;
  s.planner.params["rewire_factor"] = "1.3";
  s.optimizer.algorithm = "LD_CCSAQ";
  nlohmann::json j;
  to_json(j, s);
  PlanSettings back;
  from_json(j, back);
  EXPECT_EQ(back.planner.iterations, 321);
  EXPECT_EQ(back.planner.params.at("rewire_factor"), "1.3");
  EXPECT_EQ(back.optimizer.algorithm, "LD_CCSAQ");

  const auto rejects = [](const char* text, const char* key) {
    PlanSettings out;
    try {
      from_json(nlohmann::json::parse(text), out);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << text << " was accepted";
  };
  rejects(R"({"planner": {"iteration": 5}})", "planner.iteration");
  rejects(R"({"planer": {}})", "planer");
  rejects(R"({"planner": {"iterations": "many"}})", "planner.iterations");
  rejects(R"({"planner": {"params": {"range": 2}}})", "planner.params.range");
}

}  // namespace
}  // namespace ffr
