// `handar replay` (minimal for now): the marker hand's pose in every frame of a recording,
// a glTF model standing on the palm drawn over the frame by the off-screen renderer,
// written as DIR/replay.mp4 (and DIR/frames/*.png with --frames) with DIR/events.jsonl.
// The live application grows it into the whole pipeline.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "app/cli_common.h"
#include "app/frame_inputs.h"
#include "app/pose_pipeline.h"
#include "core/atomic_file.h"
#include "core/paths.h"
#include "render/renderer.h"

namespace handar {
namespace {

namespace fs = std::filesystem;

struct ReplayOptions {
  std::string images, video, intrinsics, hand_model, out, model;
  double model_size_mm = 90;
  bool frames = false;
};

// Model units → hand frame: the model's +y (glTF up) along the palm normal, its base on
// the palm centre, its largest side `size_mm` long.
cv::Matx44d ModelOnPalm(const GltfModel& model, double size_mm) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const GltfMesh& mesh : model.meshes)
    for (const GltfPrimitive& p : mesh.primitives)
      lo = glm::min(lo, p.min), hi = glm::max(hi, p.max);
  const glm::vec3 extent = hi - lo;
  const double largest = std::max({extent.x, extent.y, extent.z, 1e-6f});
  const double s = size_mm / largest;
  const double cx = (lo.x + hi.x) / 2, cz = (lo.z + hi.z) / 2;
  // hand = s * Rx(90°) * (model - base): x → x, y → z, z → -y.
  return cv::Matx44d(s, 0, 0, -s * cx,    //
                     0, 0, -s, s * cz,    //
                     0, s, 0, -s * lo.y,  //
                     0, 0, 0, 1);
}

void AddPoseOverlay(const HandPose& pose, const Hand* hand, const CameraIntrinsics& intrinsics,
                    Overlay* overlay) {
  overlay->Clear();
  if (hand)
    for (const Fingertip& tip : hand->fingertips)
      overlay->AddPoint(tip.position, 4, cv::Scalar(0, 255, 255));
  if (pose.tracked) overlay->AddAxes(intrinsics, pose.rvec, pose.tvec, 40, 2);
  overlay->AddText({8, 20}, pose.tracked ? "tracked" : std::string(PoseStatusName(pose.status)), 16,
                   pose.tracked ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255));
}

int RunReplay(const ReplayOptions& options, const Config& config) {
  const CameraModel camera = ReadCameraModel(options.intrinsics);
  const HandModel hand_model = LoadHandModel(options.hand_model);
  const auto source = OpenRecording(options.images, options.video);
  const GltfModel model = LoadGltf(options.model);
  fs::create_directories(options.out);
  if (options.frames) fs::create_directories(fs::path(options.out) / "frames");

  MarkerPosePipeline pipeline(config, hand_model, camera, /*track=*/true);
  const std::unique_ptr<RenderContext> context = CreateOsmesaContext(camera.image_size);
  Renderer renderer(context.get());
  const CameraIntrinsics intrinsics{camera.fx(),
                                    camera.fy(),
                                    camera.cx(),
                                    camera.cy(),
                                    camera.image_size.width,
                                    camera.image_size.height};
  renderer.SetCamera(intrinsics, 10, 10000);  // mm
  const auto gpu = renderer.Upload(model);
  ModelPose model_pose(model);
  const cv::Matx44d on_palm = ModelOnPalm(model, options.model_size_mm);

  const std::string video_path = (fs::path(options.out) / "replay.mp4").string();
  const std::string partial = (fs::path(options.out) / "replay.partial.mp4").string();
  cv::VideoWriter writer;
  std::string events;
  Overlay overlay;
  cv::Mat drawn;
  Frame frame;
  int64_t frames = 0, tracked = 0;
  while (source->Read(frame)) {
    pipeline.Process(frame.image, frame.t, source->Name());
    const HandPose& pose = pipeline.pose();
    renderer.BeginFrame(frame.image);
    if (pose.tracked)
      renderer.DrawModel(*gpu, model_pose, PoseMatrix(pose.rvec, pose.tvec) * on_palm);
    AddPoseOverlay(pose, pipeline.marker_hand(), intrinsics, &overlay);
    renderer.DrawOverlay(overlay);
    renderer.EndFrame();
    renderer.ReadColor(&drawn);
    if (!writer.isOpened() &&
        !writer.open(partial, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 30, drawn.size()))
      throw RuntimeFailure(partial + ": cannot open an MP4 writer");
    writer.write(drawn);
    if (options.frames) {
      char name[32];
      std::snprintf(name, sizeof name, "%06lld.png", static_cast<long long>(frame.index));
      cv::imwrite((fs::path(options.out) / "frames" / name).string(), drawn);
    }
    const auto add_event = [&](const char* type) {
      nlohmann::ordered_json e = {{"event", type}, {"t", frame.t}, {"frame", frame.index}};
      events += e.dump() + "\n";
    };
    if (pose.found) add_event("found");
    if (pose.lost) add_event("lost");
    if (pose.tracked) {
      nlohmann::ordered_json e = {{"event", "pose"}};
      e.update(PoseJson(frame.index, frame.t, pose, pipeline.marker_hand()));
      events += e.dump() + "\n";
    }
    ++frames;
    tracked += pose.tracked;
    if (frames % 10 == 0) std::cerr << "\rreplay: " << frames << " frames" << std::flush;
  }
  writer.release();
  if (frames == 0) throw InputError(source->Name() + ": no frames");
  fs::rename(partial, video_path);
  WriteFileAtomically((fs::path(options.out) / "events.jsonl").string(), events);
  std::cerr << "\r";
  std::cout << video_path << ": " << frames << " frames, the hand tracked in " << tracked << "\n";
  return 0;
}

}  // namespace

void AddReplayCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<ReplayOptions>();
  options->model = DataPath("assets/models/teapot.glb");
  CLI::App* command = AddCommand(
      app, "replay", "a recording with the model drawn on the marker hand (MP4 + events)", common,
      exit_code, [options](const Config& config) { return RunReplay(*options, config); });
  command->add_option("--images", options->images, "folder of frames, sorted by name (30 fps)");
  command->add_option("--video", options->video, "video file");
  command->add_option("--intrinsics", options->intrinsics, "camera file (calibrate-camera)")
      ->required();
  command->add_option("--out", options->out, "output folder")->required();
  command->add_option("--model", options->model, "glTF model (default: the teapot)");
  command->add_option("--model-size-mm", options->model_size_mm, "largest side of the model, mm")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_flag("--frames", options->frames, "also write every drawn frame as a PNG");
  AddHandModelOption(command, &options->hand_model);
}

}  // namespace handar
