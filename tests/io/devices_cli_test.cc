// `handar devices` run as a user would: with no video nodes, with nodes that are not
// cameras, and in JSON. The directory scanned is a test folder (--dev-dir), so the result
// does not depend on the cameras of the machine.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace handar {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class DevicesCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("handar_devices_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "dev");
  }
  void TearDown() override { fs::remove_all(dir_); }

  CliRun Devices(const std::string& extra = "") {
    const std::string command = std::string(HANDAR_BINARY) + " devices --dev-dir '" +
                                (dir_ / "dev").string() + "' " + extra + " > '" +
                                (dir_ / "out").string() + "' 2> '" + (dir_ / "err").string() + "'";
    const int status = std::system(command.c_str());
    CliRun run;
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    run.out = Slurp(dir_ / "out");
    run.err = Slurp(dir_ / "err");
    return run;
  }

  fs::path dir_;
};

TEST_F(DevicesCli, NoVideoNodesIsNoCameraFound) {
  const CliRun run = Devices();
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.out, "");
  EXPECT_EQ(run.err, "handar: error: no camera found: no " + (dir_ / "dev").string() +
                         "/video* devices (is a webcam plugged in and its driver loaded?)\n");
}

TEST_F(DevicesCli, NodesThatAreNotCamerasAreListedWithTheReason) {
  std::ofstream(dir_ / "dev" / "video10") << "plain file";
  fs::create_symlink("/dev/null", dir_ / "dev" / "video2");
  std::ofstream(dir_ / "dev" / "videos") << "not a video node name";
  const CliRun run = Devices();
  EXPECT_EQ(run.exit_code, 1);
  const std::string dev = (dir_ / "dev").string();
  EXPECT_EQ(run.out, dev + "/video2 is not a camera (not a V4L2 device)\n" + dev +
                         "/video10 is not a camera (not a device node)\n");
  EXPECT_EQ(run.err,
            "handar: error: no camera found: none of the 2 video devices is a capture device\n");
}

TEST_F(DevicesCli, JsonHasOneObjectPerNode) {
  fs::create_symlink("/dev/null", dir_ / "dev" / "video0");
  const CliRun run = Devices("--json");
  EXPECT_EQ(run.exit_code, 1);
  const auto line = nlohmann::json::parse(run.out);
  EXPECT_EQ(line["device"], (dir_ / "dev" / "video0").string());
  EXPECT_EQ(line["error"],
            (dir_ / "dev" / "video0").string() + " is not a camera (not a V4L2 device)");
}

}  // namespace
}  // namespace handar
