#include "synth/thermal_protocol.h"

#include <algorithm>

namespace handar {

const std::vector<SimulatedUser>& SimulatedUsers() {
  // id, outdoor, fingertip, palm, press length, pad radius. Users 4 and 8 have cold
  // fingertips (4 colder than the room: a cold print), the group the paper set aside.
  static const std::vector<SimulatedUser> users = {
      {1, false, 33.5, 34.5, 0.45, 5.5}, {2, false, 31.0, 33.5, 0.35, 5.0},
      {3, false, 29.0, 33.0, 0.60, 6.0}, {4, false, 21.0, 30.0, 0.50, 5.5},
      {5, true, 28.0, 31.0, 0.50, 5.5},  {6, true, 24.0, 29.0, 0.40, 5.0},
      {7, true, 30.0, 32.0, 0.30, 5.5},  {8, true, 20.0, 27.0, 0.70, 6.0},
  };
  return users;
}

ThermalSceneSpec ProtocolSequence(const SimulatedUser& user, const std::string& material,
                                  ProtocolAction action, uint64_t seed) {
  SceneRandom random(seed * 0x2545F4914F6CDD1Dull + 17);
  ThermalSceneSpec spec;
  spec.material = material;
  spec.ambient_c = user.outdoor ? 12 : 25;
  spec.reflected_c = user.outdoor ? -10 : 25;  // clear sky vs room walls
  spec.fps = 96;
  spec.frames = 400;
  spec.quantize_8bit = true;
  spec.seed = seed;
  const cv::Point2d centre(spec.image_size.width * spec.mm_per_px / 2 + 40,
                           spec.image_size.height * spec.mm_per_px / 2 + 40);
  const cv::Point2d view(spec.image_size.width * spec.mm_per_px,
                         spec.image_size.height * spec.mm_per_px);

  HandMotion& hand = spec.hand;
  hand.action =
      action == ProtocolAction::kTouch ? HandMotion::Action::kTouch : HandMotion::Action::kHover;
  hand.target_mm = centre + cv::Point2d(random.Normal(0, 4), random.Normal(0, 4));
  hand.approach_angle = random.Uniform(-0.7, 0.7);
  hand.t_enter = random.Uniform(0.2, 0.8);
  hand.approach_s = random.Uniform(0.35, 0.6);
  hand.descend_s = random.Uniform(0.08, 0.15);
  hand.dwell_s = std::max(0.12, user.dwell_s * random.Uniform(0.6, 1.4));
  hand.leave_s = random.Uniform(0.35, 0.6);
  hand.hover_height_mm = random.Uniform(8, 25);
  hand.pad_radius_mm = user.pad_radius_mm * random.Uniform(0.92, 1.08);
  hand.finger_c = user.finger_c + random.Normal(0, 0.5);
  hand.hand_c = user.hand_c + random.Normal(0, 0.3);
  if (action == ProtocolAction::kNoTouch) hand.dwell_s = random.Uniform(0.3, 1.0);

  // Earlier prints: a touch sequence sometimes has one where the new touch lands; a
  // no-touch sequence mostly has one or two from placing the sample.
  const auto print_at = [&](cv::Point2d mm) {
    PriorPrint p;
    p.surface_mm = mm;
    p.age_s = random.Uniform(2, 25);
    p.dwell_s = random.Uniform(0.3, 1.0);
    p.finger_c = hand.finger_c;
    p.radius_mm = hand.pad_radius_mm;
    spec.prior_prints.push_back(p);
  };
  const double draw = random.Uniform();
  if (action == ProtocolAction::kTouch) {
    if (draw < 0.35)
      print_at(hand.target_mm + cv::Point2d(random.Normal(0, 1.5), random.Normal(0, 1.5)));
  } else {
    const int prints = draw < 0.25 ? 0 : (draw < 0.75 ? 1 : 2);
    for (int i = 0; i < prints; ++i)
      print_at(centre + cv::Point2d(random.Uniform(-0.35, 0.35) * view.x,
                                    random.Uniform(-0.35, 0.35) * view.y));
  }
  // The numbering sticker of the sample.
  spec.distractor.kind = DistractorKind::kSticker;
  spec.distractor.surface_mm = centre + cv::Point2d(55, -45);
  spec.distractor.radius_mm = 6;
  return spec;
}

}  // namespace handar
