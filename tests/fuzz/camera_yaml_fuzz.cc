// Camera calibration files (--intrinsics FILE.yml): OpenCV FileStorage YAML.
#include "fuzz_target.h"
#include "vision/camera_model.h"

HANDAR_FUZZ_TARGET(camera_yaml) {
  const std::string path = handar::fuzz::WriteScratchFile("camera.yml", data);
  handar::fuzz::ExpectAcceptedOrInputError([&] { handar::ReadCameraModel(path); });
}
