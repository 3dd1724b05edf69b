// `handar synth-contacts --out DIR`: a simulated contact capture (synth/contact_capture)
// in the layout `handar contacts --capture DIR` reads: DIR/mesh.glb, DIR/camN.yml and
// DIR/camN/ (thermal sequence) per camera, and the prints' ground truth DIR/gt.json,
// written last.
#include <filesystem>
#include <iostream>

#include "app/cli_common.h"
#include "app/contact_pipeline.h"
#include "core/atomic_file.h"
#include "io/thermal_sequence.h"
#include "render/gltf_writer.h"
#include "synth/contact_capture.h"

namespace handar {
namespace fs = std::filesystem;
namespace {

struct SynthContactsOptions {
  std::string out;
  ContactCaptureSpec spec;
  int prints = -1;
};

nlohmann::ordered_json TruthJson(const ContactCapture& capture) {
  const auto vec = [](const Eigen::Vector3d& v) {
    const auto r = [](double x) { return std::round(x * 1e4) / 1e4; };
    return nlohmann::ordered_json::array({r(v.x()), r(v.y()), r(v.z())});
  };
  nlohmann::ordered_json prints = nlohmann::ordered_json::array();
  for (const ContactPrintTruth& p : capture.prints)
    prints.push_back({{"position_mm", vec(p.position_mm)},
                      {"normal", vec(p.normal)},
                      {"radius_mm", p.radius_mm},
                      {"dwell_s", p.dwell_s},
                      {"age_s", p.age_s},
                      {"finger_c", p.finger_c},
                      {"peak_rise_c", p.peak_rise_c},
                      {"seen_by", p.seen_by}});
  const ContactCaptureSpec& s = capture.spec;
  nlohmann::ordered_json spec = {{"seed", s.seed},
                                 {"material", s.material},
                                 {"ambient_c", s.ambient_c},
                                 {"cameras", s.cameras},
                                 {"image_size", {s.image_size.width, s.image_size.height}},
                                 {"frames", s.frames},
                                 {"noise_c", s.noise_c},
                                 {"quantize_8bit", s.quantize_8bit}};
  return {{"spec", spec}, {"prints", prints}};
}

int RunSynthContacts(SynthContactsOptions o) {
  if (o.prints >= 0) o.spec.min_prints = o.spec.max_prints = o.prints;
  const ContactCapture capture = SimulateContactCapture(o.spec);
  const fs::path dir(o.out);
  fs::create_directories(dir);
  std::error_code ignored;
  fs::remove(dir / "gt.json", ignored);
  SaveGlb(capture.model, (dir / "mesh.glb").string());
  for (size_t k = 0; k < capture.cameras.size(); ++k) {
    const std::string name = "cam" + std::to_string(k);
    WriteFileAtomically((dir / (name + ".yml")).string(), ContactCameraYaml(capture.cameras[k]));
    ThermalSequenceWriter writer((dir / name).string(), {9.0, std::nullopt});
    for (size_t f = 0; f < capture.frames[k].size(); ++f)
      writer.Write(capture.frames[k][f], f / 9.0);
    writer.Finish();
  }
  WriteFileAtomically((dir / "gt.json").string(), TruthJson(capture).dump(1) + "\n");
  std::cout << o.out << ": " << capture.prints.size() << " prints on " << capture.spec.material
            << ", " << capture.cameras.size() << " cameras (seed " << o.spec.seed
            << "); run: handar contacts --capture " << o.out << " --out OUT\n";
  return 0;
}

}  // namespace

void AddSynthContactsCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto o = std::make_shared<SynthContactsOptions>();
  CLI::App* command = AddCommand(
      app, "synth-contacts", "simulated thermal capture of a grasped teapot with ground truth",
      common, exit_code, [o](const Config&) { return RunSynthContacts(*o); });
  command->add_option("--out", o->out, "capture folder (mesh.glb, camN.yml, camN/, gt.json)")
      ->required();
  command->add_option("--seed", o->spec.seed, "random seed");
  command->add_option("--prints", o->prints, "number of prints (default: 2-8 from the seed)")
      ->check(CLI::Range(0, 20));
  command->add_option("--material", o->spec.material, "object material (thermal simulator's)");
  command->add_option("--frames", o->spec.frames, "frames per camera")->check(CLI::Range(1, 100));
  command->add_option("--cameras", o->spec.cameras, "thermal cameras around the object")
      ->check(CLI::Range(1, 12));
}

}  // namespace handar
