// The live application's subcommands end to end: `demo` headless on the bundled input
// against its ground truth (tracked fraction, recognised gestures, pressed keys), events
// over UDP, and the bad-input contract of replay and run (truncated video, thermal
// timestamps that do not overlap, a device that is not a camera, an unsupported file).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <set>
#include <sstream>

#include "gesture/gesture_classifier.h"
#include "support/cli_test.h"

namespace handar {
namespace {

namespace fs = std::filesystem;
const fs::path kDemo = fs::path(HANDAR_SOURCE_ROOT) / "assets/demo";

using test::CliRun;
using test::JsonLines;
using test::Slurp;

class LiveCli : public test::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    environment_ = "env -u DISPLAY -u WAYLAND_DISPLAY";  // headless, as on a server
  }
  static int64_t VideoFrames(const fs::path& path) {
    cv::VideoCapture video(path.string());
    int64_t frames = 0;
    cv::Mat image;
    while (video.read(image)) ++frames;
    return frames;
  }
  // The first `count` demo frames copied to DIR/name.
  fs::path DemoFrames(int count, const std::string& name = "frames") const {
    const fs::path out = dir_ / name;
    fs::create_directories(out);
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(kDemo / "frames")) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (int i = 0; i < count && i < static_cast<int>(files.size()); ++i)
      fs::copy_file(files[i], out / files[i].filename());
    return out;
  }
};

TEST_F(LiveCli, DemoHeadlessMatchesTheBundledGroundTruth) {
  const CliRun run = Handar("demo --out " + (dir_ / "demo").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("no camera found"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("demo.mp4"), std::string::npos) << run.out;
  const std::vector<nlohmann::json> truth = JsonLines(Slurp(kDemo / "gt.jsonl"));
  ASSERT_GT(truth.size(), 50u);
  EXPECT_EQ(VideoFrames(dir_ / "demo/demo.mp4"), static_cast<int64_t>(truth.size()));
  EXPECT_FALSE(fs::exists(dir_ / "demo/demo.mp4.partial.mp4"));

  const std::vector<nlohmann::json> events = JsonLines(Slurp(dir_ / "demo/events.jsonl"));
  std::set<int64_t> tracked;
  std::vector<std::string> presses;
  // The active command of every frame, from the gesture_start / gesture_end events.
  std::vector<std::string> active(truth.size());
  for (const auto& e : events) {
    ASSERT_TRUE(e.contains("event") && e.contains("t")) << e.dump();
    const std::string type = e["event"];
    if (type == "pose" && e["tracked"] == true) tracked.insert(e["frame"].get<int64_t>());
    if (type == "press") presses.push_back(e["widget"]);
    if (type == "gesture_start")
      for (size_t f = e["frame"].get<size_t>(); f < active.size(); ++f) active[f] = e["gesture"];
    if (type == "gesture_end")
      for (size_t f = e["frame"].get<size_t>(); f < active.size(); ++f)
        if (active[f] == e["gesture"]) active[f].clear();
  }
  // Tracked: of the frames where the left hand is in view (93.3 % measured).
  int in_view = 0;
  for (const auto& line : truth)
    for (const auto& hand : line["hands"])
      if (hand["side"] == "left" && hand["in_view"] == true) ++in_view;
  ASSERT_GT(in_view, 0);
  EXPECT_GE(static_cast<double>(tracked.size()) / in_view, 0.6)
      << tracked.size() << " of " << in_view;

  // Each gesture shown is the active command over most of the frames that show it (from
  // the debounce delay on: the command starts on the delay's last frame).
  const size_t delay = GestureClassifierParams{}.debounce_frames - 1;
  std::map<std::string, std::pair<int, int>> shown;  // gesture -> frames shown, active
  for (size_t f = 0; f < truth.size(); ++f) {
    if (truth[f]["gesture"].is_null()) continue;
    const std::string g = truth[f]["gesture"];
    if (f >= delay && !truth[f - delay]["gesture"].is_null() && truth[f - delay]["gesture"] == g) {
      ++shown[g].first;
      shown[g].second += active[f] == g;
    }
  }
  EXPECT_EQ(shown.size(), 2u);
  for (const auto& [gesture, counts] : shown)
    EXPECT_GE(counts.second, 0.8 * counts.first) << gesture << ": active on " << counts.second
                                                 << " of " << counts.first << " frames";

  // Presses: the keys touched in the thermal sequence, in order, nothing else.
  std::vector<std::string> touched;
  for (const auto& touch : nlohmann::json::parse(Slurp(kDemo / "thermal_gt.json")))
    touched.push_back(touch["widget"]);
  EXPECT_EQ(presses, touched);
}

TEST_F(LiveCli, EventsGoToAUdpPort) {
  const int receiver = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(receiver, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(receiver, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  socklen_t length = sizeof address;
  ASSERT_EQ(getsockname(receiver, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const int port = ntohs(address.sin_port);
  int buffer = 1 << 22;
  setsockopt(receiver, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);

  const fs::path frames = DemoFrames(20);
  const CliRun run =
      Handar("replay --images " + frames.string() + " --intrinsics " +
             (kDemo / "intrinsics.yml").string() + " --out " + (dir_ / "replay").string() +
             " --events udp://127.0.0.1:" + std::to_string(port));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<nlohmann::json> file_events = JsonLines(Slurp(dir_ / "replay/events.jsonl"));
  ASSERT_FALSE(file_events.empty());
  std::vector<nlohmann::json> received;
  char datagram[65536];
  for (;;) {
    const ssize_t n = recv(receiver, datagram, sizeof datagram, MSG_DONTWAIT);
    if (n <= 0) break;
    received.push_back(nlohmann::json::parse(std::string(datagram, n)));
  }
  close(receiver);
  // Every event of the file arrived, one per datagram, in order.
  EXPECT_EQ(received, file_events);
}

TEST_F(LiveCli, TruncatedVideoKeepsTheFramesBefore) {
  const fs::path video = dir_ / "input.avi";
  {
    // FFmpeg's AVI muxer: frames stay readable without the index at the end.
    const cv::Size size = cv::imread((kDemo / "frames/000000.jpg").string()).size();
    cv::VideoWriter writer(video.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                           30, size);
    ASSERT_TRUE(writer.isOpened());
    for (const auto& entry : fs::directory_iterator(DemoFrames(40)))
      writer.write(cv::imread(entry.path().string()));
  }
  fs::resize_file(video, fs::file_size(video) / 2);
  const CliRun run =
      Handar("replay --video " + video.string() + " --intrinsics " +
             (kDemo / "intrinsics.yml").string() + " --out " + (dir_ / "replay").string());
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("handar: error: "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("truncated"), std::string::npos) << run.err;
  const int64_t written = VideoFrames(dir_ / "replay/replay.mp4");
  EXPECT_GT(written, 5);
  EXPECT_LT(written, 40);
  EXPECT_GT(JsonLines(Slurp(dir_ / "replay/events.jsonl")).size(), 0u);
}

TEST_F(LiveCli, ThermalTimesOutsideTheVideoAreOneError) {
  const fs::path thermal = dir_ / "thermal";
  fs::copy(kDemo / "thermal", thermal);
  std::ifstream in(kDemo / "thermal/timestamps.txt");
  std::ofstream shifted(thermal / "timestamps.txt");
  for (double t; in >> t;) shifted << t + 100 << "\n";
  shifted.close();
  const CliRun run = Handar("replay --images " + DemoFrames(20).string() + " --thermal " +
                            thermal.string() + " --out " + (dir_ / "replay").string());
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("do not overlap"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "replay/replay.mp4"));
}

TEST_F(LiveCli, RunSaysWhenThereIsNoCamera) {
  const CliRun missing = Handar("run --camera /dev/video57");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no camera found"), std::string::npos) << missing.err;
  const CliRun not_camera = Handar("run --camera /dev/null");
  EXPECT_EQ(not_camera.exit_code, 2);
  EXPECT_NE(not_camera.err.find("handar: error: "), std::string::npos) << not_camera.err;
  EXPECT_EQ(std::count(not_camera.err.begin(), not_camera.err.end(), '\n'), 1) << not_camera.err;
}

TEST_F(LiveCli, AFileThatIsNoVideoIsOneError) {
  std::ofstream(dir_ / "notes.mp4") << "not a video\n";
  const CliRun run =
      Handar("replay --video " + (dir_ / "notes.mp4").string() + " --out " + (dir_ / "r").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("handar: error: "), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "r/replay.mp4"));
}

}  // namespace
}  // namespace handar
