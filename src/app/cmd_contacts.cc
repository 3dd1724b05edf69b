// `handar contacts`: contact points of a grasp from several thermal views of the object
// after it (002): DIR/contacts.json and DIR/contacts.png (the overlay), both written whole.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "app/cli_common.h"
#include "app/contact_pipeline.h"
#include "core/atomic_file.h"
#include "render/gltf_model.h"
#include "render/obj_model.h"

namespace handar {
namespace fs = std::filesystem;
namespace {

struct ContactsOptions {
  std::string capture, mesh, out;
  std::vector<std::string> cameras, thermals;
};

// A capture folder as synth-contacts writes it: mesh.glb, camN.yml and camN/ per camera.
void ExpandCapture(ContactsOptions* o) {
  const fs::path dir(o->capture);
  if (!fs::is_directory(dir)) throw InputError(o->capture + ": no such capture folder");
  if (o->mesh.empty()) o->mesh = (dir / "mesh.glb").string();
  std::vector<std::string> found;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".yml") found.push_back(entry.path().string());
  std::sort(found.begin(), found.end());
  if (found.empty()) throw InputError(o->capture + ": no camera file (*.yml) in the capture");
  for (const std::string& yml : found) {
    o->cameras.push_back(yml);
    o->thermals.push_back((fs::path(yml).parent_path() / fs::path(yml).stem()).string());
  }
}

int RunContacts(ContactsOptions o, const Config& config) {
  if (!o.capture.empty()) ExpandCapture(&o);
  if (o.mesh.empty()) throw InputError("contacts: give --mesh (or --capture DIR)");
  if (o.cameras.empty())
    throw InputError("contacts: give --camera FILE.yml --thermal PATH per view");
  if (o.cameras.size() != o.thermals.size())
    throw InputError("contacts: " + std::to_string(o.cameras.size()) + " --camera but " +
                     std::to_string(o.thermals.size()) + " --thermal; give one of each per view");
  const GltfModel model = LoadMeshFile(o.mesh);
  std::vector<ContactView> views;
  for (size_t k = 0; k < o.cameras.size(); ++k) {
    views.push_back(
        {o.cameras[k], ReadContactCamera(o.cameras[k]), ReadThermalView(o.thermals[k])});
    CheckFrameSize(views.back().camera.model, views.back().celsius.size(),
                   o.thermals[k] + " (camera " + o.cameras[k] + ")");
  }
  ContactPipeline pipeline(model, config.contact_regions, config.contacts);
  const ContactMapResult result = pipeline.Run(views);
  const cv::Mat overlay = pipeline.Overlay(views, result.contacts);

  fs::create_directories(o.out);
  WriteFileAtomically((fs::path(o.out) / "contacts.json").string(),
                      ContactsJson(result).dump(1) + "\n");
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", overlay, png)) throw RuntimeFailure("contacts: PNG encoding failed");
  WriteFileAtomically((fs::path(o.out) / "contacts.png").string(),
                      std::string(png.begin(), png.end()));
  for (const ContactViewReport& v : result.views)
    std::cout << v.name << ": object " << v.object_c << " C, " << v.regions << " warm regions, "
              << v.mapped << " on the object\n";
  std::cout << result.contacts.size() << " contacts -> "
            << (fs::path(o.out) / "contacts.json").string() << ", "
            << (fs::path(o.out) / "contacts.png").string() << "\n";
  return 0;
}

}  // namespace

void AddContactsCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto o = std::make_shared<ContactsOptions>();
  CLI::App* command =
      AddCommand(app, "contacts", "contact points on an object from thermal views after a grasp",
                 common, exit_code, [o](const Config& config) { return RunContacts(*o, config); });
  command->add_option("--capture", o->capture,
                      "capture folder (mesh.glb, camN.yml + camN/ per camera, as synth-contacts)");
  command->add_option("--mesh", o->mesh, "object mesh in mm (.glb, .gltf or .obj)");
  command->add_option("--camera", o->cameras,
                      "camera file (intrinsics + object pose, YAML), once per view");
  command->add_option("--thermal", o->thermals,
                      "thermal folder or 16-bit PNG of that camera, once per view, same order");
  command->add_option("--out", o->out, "output folder (contacts.json, contacts.png)")->required();
}

}  // namespace handar
