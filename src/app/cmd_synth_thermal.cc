// `handar synth-thermal --out DIR ...`: a simulated thermal sequence (synth/thermal_scene)
// in the on-disk format, with its ground truth in DIR/gt.json (written last).
#include <filesystem>
#include <iostream>

#include "app/cli_common.h"
#include "core/atomic_file.h"
#include "io/thermal_sequence.h"
#include "synth/thermal_protocol.h"

namespace handar {
namespace {

struct SynthThermalOptions {
  std::string out, material = "paper", action = "touch", distractor;
  int user = 1, frames = 400, fingers = 1, prior_prints = -1;
  uint64_t seed = 1;
  double fps = 96, mm_per_px = 2.0;
  bool full_range = false;
  std::vector<double> target_mm;  // where the finger lands, surface mm (default: the protocol's)
  double t_enter = -1;            // when the hand starts moving in, s (default: the protocol's)
};

int RunSynthThermal(const SynthThermalOptions& o) {
  const auto& users = SimulatedUsers();
  if (o.user < 1 || o.user > static_cast<int>(users.size()))
    throw InputError("--user must be 1.." + std::to_string(users.size()));
  ThermalMaterialByName(o.material);  // names the known materials when unknown
  ThermalSceneSpec spec = ProtocolSequence(
      users[o.user - 1], o.material,
      o.action == "touch" ? ProtocolAction::kTouch : ProtocolAction::kNoTouch, o.seed);
  if (o.action == "none") spec.hand.action = HandMotion::Action::kNone;
  spec.frames = o.frames;
  spec.fps = o.fps;
  spec.mm_per_px = o.mm_per_px;
  spec.quantize_8bit = !o.full_range;
  if (o.prior_prints == 0) spec.prior_prints.clear();
  if (o.target_mm.size() == 2) spec.hand.target_mm = cv::Point2d(o.target_mm[0], o.target_mm[1]);
  if (o.t_enter >= 0) spec.hand.t_enter = o.t_enter;
  if (!o.distractor.empty()) {
    spec.distractor.kind = o.distractor == "none"      ? DistractorKind::kNone
                           : o.distractor == "sticker" ? DistractorKind::kSticker
                                                       : DistractorKind::kReflection;
  }
  // Further fingers side by side with the first, across the approach direction.
  const cv::Point2d across(std::cos(spec.hand.approach_angle), -std::sin(spec.hand.approach_angle));
  for (int f = 1; f < o.fingers; ++f) spec.hand.extra_fingers_mm.push_back(across * (30.0 * f));

  ThermalSceneSimulator simulator(spec);
  ThermalSequenceWriter writer(o.out, {spec.fps, spec.mm_per_px});
  std::error_code ignored;
  std::filesystem::remove(std::filesystem::path(o.out) / "gt.json", ignored);
  cv::Mat frame;
  double t;
  while (simulator.Next(&frame, &t)) writer.Write(frame, t);
  writer.Finish();
  WriteFileAtomically((std::filesystem::path(o.out) / "gt.json").string(),
                      GroundTruthJson(simulator).dump(1) + "\n");
  std::cout << o.out << ": " << spec.frames << " frames of " << spec.material << " (" << o.action
            << ", user " << o.user << ", seed " << o.seed << ")\n";
  return 0;
}

}  // namespace

void AddSynthThermalCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto o = std::make_shared<SynthThermalOptions>();
  CLI::App* command = AddCommand(
      app, "synth-thermal", "simulated thermal touch sequence with ground truth (gt.json)", common,
      exit_code, [o](const Config&) { return RunSynthThermal(*o); });
  command->add_option("--out", o->out, "output folder (frames, meta.json, timestamps.txt, gt.json)")
      ->required();
  command->add_option("--material", o->material,
                      "surface material (paper, ceramic, pvc, foam, "
                      "cardboard, laminate, glass, thin_plastic, steel, multilayer_board)");
  command->add_option("--action", o->action, "touch, hover (no touch) or none (no hand)")
      ->check(CLI::IsMember({"touch", "hover", "none"}));
  command->add_option("--user", o->user, "simulated user 1-8 (1-4 indoors, 5-8 outdoors)");
  command->add_option("--seed", o->seed, "random seed");
  command->add_option("--frames", o->frames, "frames")->check(CLI::Range(1, 100000));
  command->add_option("--fps", o->fps, "frame rate")->check(CLI::Range(1.0, 1000.0));
  command->add_option("--mm-per-px", o->mm_per_px, "surface scale")->check(CLI::PositiveNumber);
  command->add_option("--fingers", o->fingers, "fingers touching at once")->check(CLI::Range(1, 3));
  command->add_option("--prior-prints", o->prior_prints,
                      "0 drops the prints left before the start");
  command->add_option("--distractor", o->distractor, "none, sticker or reflection")
      ->check(CLI::IsMember({"none", "sticker", "reflection"}));
  command->add_option("--target-mm", o->target_mm, "where the finger lands: X Y in surface mm")
      ->expected(2);
  command->add_option("--t-enter", o->t_enter, "when the hand starts moving in, s")
      ->check(CLI::Range(0.0, 1000.0));
  command->add_flag("--full-range", o->full_range,
                    "keep centikelvin resolution (default: 8 bits over 25 degrees, paper 3.1)");
}

}  // namespace handar
