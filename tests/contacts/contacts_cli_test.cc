// `handar synth-contacts` and `handar contacts` end to end, and one error line with exit 2
// for each kind of bad input: a camera that sees nothing of the object, a broken mesh, an
// image whose size is not the calibrated one.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "support/cli_test.h"

namespace handar {
namespace {
namespace fs = std::filesystem;
using test::Slurp;
using test::WriteFile;

class ContactsCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    capture_ = fs::temp_directory_path() / ("handar_contacts_cli_" + std::to_string(getpid()));
    fs::remove_all(capture_);
    const std::string command = std::string(HANDAR_BINARY) + " synth-contacts --out " +
                                capture_.string() + " --seed 4 --prints 4 >/dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0);
  }
  static void TearDownTestSuite() { fs::remove_all(capture_); }
  void SetUp() override {
    dir_ = capture_ /
           ("t_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  int Run(const std::string& args) {
    test::CliRun run = test::RunHandar(args, dir_);
    out_ = std::move(run.out);
    err_ = std::move(run.err);
    return run.exit_code;
  }
  void ExpectInputError(const std::string& args, const std::string& mentions) {
    SCOPED_TRACE(args);
    test::ExpectInputError(test::RunHandar(args, dir_), mentions);
    EXPECT_FALSE(fs::exists(dir_ / "out" / "contacts.json"));
  }
  // The capture's views as explicit --camera/--thermal pairs, camera 1's file replaced.
  std::string Views(const fs::path& camera1) const {
    std::string args;
    for (int k = 0; k < 4; ++k) {
      const fs::path yml = k == 1 ? camera1 : capture_ / ("cam" + std::to_string(k) + ".yml");
      args += " --camera " + yml.string() + " --thermal " +
              (capture_ / ("cam" + std::to_string(k))).string();
    }
    return args;
  }
  static fs::path capture_;
  fs::path dir_;
  std::string out_, err_;
};
fs::path ContactsCli::capture_;

TEST_F(ContactsCli, MapsTheSimulatedPrintsIntoJsonAndOverlay) {
  const nlohmann::json gt = nlohmann::json::parse(Slurp(capture_ / "gt.json"));
  ASSERT_EQ(gt["prints"].size(), 4u);
  ASSERT_EQ(Run("contacts --capture " + capture_.string() + " --out " + (dir_ / "out").string()), 0)
      << err_;
  const nlohmann::json result = nlohmann::json::parse(Slurp(dir_ / "out" / "contacts.json"));
  ASSERT_EQ(result["contacts"].size(), 4u) << result.dump(1);
  ASSERT_EQ(result["views"].size(), 4u);
  for (const auto& print : gt["prints"]) {
    double nearest = 1e9;
    for (const auto& c : result["contacts"]) {
      double d2 = 0;
      for (int i = 0; i < 3; ++i) {
        const double d = c["position_mm"][i].get<double>() - print["position_mm"][i].get<double>();
        d2 += d * d;
      }
      nearest = std::min(nearest, std::sqrt(d2));
    }
    EXPECT_LT(nearest, 4.0);
  }
  const cv::Mat overlay = cv::imread((dir_ / "out" / "contacts.png").string(), cv::IMREAD_COLOR);
  EXPECT_EQ(overlay.cols, 4 * 320);
  EXPECT_EQ(overlay.rows, 256);
}

TEST_F(ContactsCli, CameraThatSeesNothingOfTheObject) {
  std::string yml = Slurp(capture_ / "cam1.yml");
  const size_t at = yml.find("tvec");
  ASSERT_NE(at, std::string::npos);
  yml = yml.substr(0, at) +
        "tvec: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ 0., 0., -800. ]\n";
  WriteFile(dir_ / "away.yml", yml);
  ExpectInputError("contacts --mesh " + (capture_ / "mesh.glb").string() +
                       Views(dir_ / "away.yml") + " --out " + (dir_ / "out").string(),
                   "sees nothing of the object");
}

TEST_F(ContactsCli, BrokenMeshFile) {
  WriteFile(dir_ / "broken.glb", "glTF\x02\0\0\0 not really a binary glTF");
  ExpectInputError("contacts --mesh " + (dir_ / "broken.glb").string() +
                       Views(capture_ / "cam1.yml") + " --out " + (dir_ / "out").string(),
                   "broken.glb");
  WriteFile(dir_ / "broken.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
  ExpectInputError("contacts --mesh " + (dir_ / "broken.obj").string() +
                       Views(capture_ / "cam1.yml") + " --out " + (dir_ / "out").string(),
                   "broken.obj:3: face index 7 out of range");
}

TEST_F(ContactsCli, ImageSizeThatIsNotTheCalibratedOne) {
  std::string yml = Slurp(capture_ / "cam1.yml");
  const size_t at = yml.find("image_width: 320");
  ASSERT_NE(at, std::string::npos);
  yml.replace(at, 16, "image_width: 640");
  WriteFile(dir_ / "wide.yml", yml);
  ExpectInputError("contacts --mesh " + (capture_ / "mesh.glb").string() +
                       Views(dir_ / "wide.yml") + " --out " + (dir_ / "out").string(),
                   "320x256");
}

TEST_F(ContactsCli, UnequalCameraAndThermalCounts) {
  ExpectInputError("contacts --mesh " + (capture_ / "mesh.glb").string() + " --camera " +
                       (capture_ / "cam0.yml").string() + " --out " + (dir_ / "out").string(),
                   "--thermal");
}

}  // namespace
}  // namespace handar
