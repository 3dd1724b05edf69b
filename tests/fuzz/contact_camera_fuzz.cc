// Contact-map camera files (contacts --camera F): a camera model plus the object's pose in
// it (rvec, tvec), OpenCV FileStorage YAML.
#include "app/contact_pipeline.h"
#include "fuzz_target.h"

HANDAR_FUZZ_TARGET(contact_camera) {
  const std::string path = handar::fuzz::WriteScratchFile("contact_camera.yml", data);
  handar::fuzz::ExpectAcceptedOrInputError([&] { handar::ReadContactCamera(path); });
}
