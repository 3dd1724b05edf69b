// The hand model file: the default loads and is a left hand in the documented frame;
// corrupt files, missing fields, non-finite or degenerate points are errors naming the
// file; HandModelFromPoints puts measured points into the hand frame.
#include "vision/hand_model.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "core/paths.h"

namespace handar {
namespace {

namespace fs = std::filesystem;

TEST(HandModel, DefaultIsALeftHandInTheHandFrame) {
  const HandModel model = LoadHandModel(DataPath(kDefaultHandModel));
  EXPECT_LT(model.palm_center.norm(), 1e-9);
  EXPECT_GT(model.fingertips[2].y(), 80);  // y points along the middle finger
  EXPECT_LT(std::abs(model.fingertips[2].x()), 0.3 * model.fingertips[2].y());
  EXPECT_LT(model.fingertips[0].x(), 0);  // left hand: thumb at negative x
  EXPECT_GT(model.fingertips[4].x(), 0);
  for (int i = 0; i < 4; ++i) EXPECT_LT(model.fingertips[i].x(), model.fingertips[i + 1].x());
  const auto json = HandModelToJson(model);
  const HandModel back = HandModelFromJson(nlohmann::json::parse(json.dump()), "round trip");
  for (int i = 0; i < 5; ++i) EXPECT_LT((back.fingertips[i] - model.fingertips[i]).norm(), 1e-3);
}

class HandModelFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("handar_hand_model_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // The error loading `text`; it must name the file.
  std::string ErrorOf(const std::string& text) {
    const std::string path = (dir_ / "hand.json").string();
    std::ofstream(path) << text;
    try {
      LoadHandModel(path);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kBadInput);
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      return e.what();
    }
    ADD_FAILURE() << "no error for " << text;
    return "";
  }
  fs::path dir_;
};

const char* kTips = R"([[-72,45,15],[-27,117,0],[0,128,0],[24,118,0],[48,92,0]])";

std::string Model(const std::string& palm, const std::string& tips, int version = 1) {
  return R"({"format":"handar-hand-model","version":)" + std::to_string(version) +
         R"(,"palm_center":)" + palm + R"(,"fingertips":)" + tips + "}";
}

TEST_F(HandModelFile, BadFilesAreErrorsNamingTheFile) {
  EXPECT_NE(ErrorOf("{\"format\":").find("not valid JSON"), std::string::npos);
  EXPECT_NE(ErrorOf(Model("[0,0,0]", kTips, 7)).find("version 7"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"format":"handar-hand-model","version":1,"palm_center":[0,0,0]})")
                .find("no 'fingertips'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Model("[0,0]", kTips)).find("palm_center"), std::string::npos);
  EXPECT_NE(ErrorOf(Model("[0,0,0]", R"([[1,2,3]])")).find("five points"), std::string::npos);
  EXPECT_NE(
      ErrorOf(Model("[0,0,0]", R"([["nan",45,15],[-27,117,0],[0,128,0],[24,118,0],[48,92,0]])"))
          .find("thumb"),
      std::string::npos);
  EXPECT_NE(
      ErrorOf(Model("[0,0,0]", R"([[1e999,45,15],[-27,117,0],[0,128,0],[24,118,0],[48,92,0]])"))
          .find("not valid JSON"),
      std::string::npos);
  EXPECT_NE(
      ErrorOf(Model("[0,0,0]", R"([[-72,45,15],[-27,117,0],[-25,118,0],[24,118,0],[48,92,0]])"))
          .find("within 10 mm"),
      std::string::npos);
  const std::string missing = (dir_ / "nope.json").string();
  EXPECT_THROW(LoadHandModel(missing), Error);
}

TEST(HandModel, NonFiniteNumbersAreRejected) {
  nlohmann::json json = nlohmann::json::parse(Model("[0,0,0]", kTips));
  json["fingertips"][3][1] = std::nan("");
  try {
    HandModelFromJson(json, "in memory");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'fingertips' ring holds a non-finite number"),
              std::string::npos)
        << e.what();
  }
}

TEST(HandModel, FromPointsExpressesAMeasuredLayoutInTheHandFrame) {
  HandModel truth;  // a layout whose y axis points at the middle tip, as calibrate-hand's does
  truth.fingertips = {Eigen::Vector3d(-72, 45, 15), Eigen::Vector3d(-27, 117, 0),
                      Eigen::Vector3d(0, 128, 0), Eigen::Vector3d(24, 118, 0),
                      Eigen::Vector3d(48, 92, 0)};
  // The hand placed in some other frame by a rotation and a shift.
  const Eigen::Matrix3d r =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  const Eigen::Vector3d shift(100, -50, 400);
  std::array<Eigen::Vector3d, 5> tips;
  for (int i = 0; i < 5; ++i) tips[i] = r * truth.fingertips[i] + shift;
  const HandModel back = HandModelFromPoints(tips, shift, r.col(2), "test");
  for (int i = 0; i < 5; ++i) EXPECT_LT((back.fingertips[i] - truth.fingertips[i]).norm(), 1e-9);
}

}  // namespace
}  // namespace handar
