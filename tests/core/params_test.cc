#include "core/params.h"

#include <gtest/gtest.h>

#include "app/config.h"

namespace handar {
namespace {

TEST(Config, DumpRoundTripsToDefaults) {
  const nlohmann::json dumped = ConfigToJson(Config{});
  const Config loaded = ConfigFromJson(dumped, "dump");
  EXPECT_EQ(ConfigToJson(loaded), dumped);
  EXPECT_EQ(dumped["skin"]["cb_min"], SkinParams{}.cb_min);
}

TEST(Config, OverridesOnlyGivenKeys) {
  const Config c = ConfigFromJson(nlohmann::json::parse(R"({"skin":{"cr_min":140}})"), "f.json");
  EXPECT_EQ(c.features.skin.cr_min, 140);
  EXPECT_EQ(c.features.skin.cr_max, SkinParams{}.cr_max);
}

void ExpectInputError(const char* json, const std::string& mentions) {
  try {
    ConfigFromJson(nlohmann::json::parse(json), "f.json");
    FAIL() << "accepted " << json;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_NE(std::string(e.what()).find(mentions), std::string::npos) << e.what();
  }
}

TEST(Config, UnknownKeysAreNamed) {
  ExpectInputError(R"({"skin":{"cb_minimum":3}})", "skin.cb_minimum");
  ExpectInputError(R"({"skn":{}})", "skn");
}

TEST(Config, OutOfRangeAndWrongTypesAreNamed) {
  ExpectInputError(R"({"skin":{"cb_min":300}})", "skin.cb_min");
  ExpectInputError(R"({"fingertips":{"max_angle_deg":-1}})", "fingertips.max_angle_deg");
  ExpectInputError(R"({"skin":{"adaptive":"yes"}})", "skin.adaptive");
  ExpectInputError(R"({"identity":{"left_hand_image_side":"up"}})",
                   "identity.left_hand_image_side");
  ExpectInputError(R"({"skin":{"cb_min":200,"cb_max":100}})", "skin.cb_min");
  ExpectInputError(R"({"skin":[]})", "skin");
  ExpectInputError(R"({"tracker":{"max_missed_frames":1e12}})", "tracker.max_missed_frames");
}

}  // namespace
}  // namespace handar
