// `handar pose`: the pose of the marker hand in every frame of a recording, one JSON
// line per frame (docs/architecture.md, "JSON lines") or one summary line.
#include <iostream>

#include "app/cli_common.h"
#include "app/frame_inputs.h"
#include "app/json_out.h"
#include "app/pose_pipeline.h"
#include "core/paths.h"

namespace handar {
namespace {

struct PoseOptions {
  std::string images, video, intrinsics, hand_model;
  bool json = false;
};

void PrintPoseSummary(int64_t frame, const HandPose& pose) {
  std::cout << "frame " << frame << ": ";
  if (!pose.drawn()) {
    std::cout << "not tracked (" << PoseStatusName(pose.status) << ")\n";
    return;
  }
  if (!pose.tracked()) std::cout << "held (" << PoseStatusName(pose.status) << "), ";
  std::cout << "tvec (" << RoundTo(pose.tvec[0], 0.1) << ", " << RoundTo(pose.tvec[1], 0.1) << ", "
            << RoundTo(pose.tvec[2], 0.1) << ") mm, " << (pose.palm_faces_camera ? "palm" : "back")
            << " toward the camera";
  if (pose.tracked())
    std::cout << ", " << pose.inliers << " points, " << RoundTo(pose.reproj_px, 0.01) << " px";
  std::cout << "\n";
}

int RunPose(const PoseOptions& options, const Config& config) {
  const CameraModel camera = ReadCameraModel(options.intrinsics);
  const HandModel model = LoadHandModel(options.hand_model);
  const auto source = OpenRecording(options.images, options.video);
  MarkerPosePipeline pipeline(config, model, camera, /*track=*/true);
  Frame frame;
  while (source->Read(frame)) {
    pipeline.Process(frame.image, frame.t, source->Name());
    if (options.json)
      std::cout << PoseJson(frame.index, frame.t, pipeline.pose(), pipeline.marker_hand()).dump()
                << "\n";
    else
      PrintPoseSummary(frame.index, pipeline.pose());
  }
  if (!source->EndReason().empty()) throw RuntimeFailure(source->EndReason());
  return 0;
}

}  // namespace

void AddHandModelOption(CLI::App* command, std::string* path) {
  *path = DataPath(kDefaultHandModel);
  command->add_option("--hand-model", *path, "hand model file (default: the bundled adult hand)");
}

void AddPoseCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<PoseOptions>();
  CLI::App* command =
      AddCommand(app, "pose", "pose of the marker hand per frame of a recording", common, exit_code,
                 [options](const Config& config) { return RunPose(*options, config); });
  command->add_option("--images", options->images, "folder of frames, sorted by name (30 fps)");
  command->add_option("--video", options->video, "video file");
  command->add_option("--intrinsics", options->intrinsics, "camera file (calibrate-camera)")
      ->required();
  AddHandModelOption(command, &options->hand_model);
  command->add_flag("--json", options->json, "one JSON line per frame instead of a summary");
}

}  // namespace handar
