// The evaluation protocol of Kurz (000, section 5.1) in simulation: simulated users
// (four indoors at 25 degrees C, four outdoors at 12 under a cold sky, with fingertips
// from cold to warm) each touch every material sample once at its centre and once only
// move the hand over it. As in the paper's recordings: 400 frames at 96 Hz, 8-bit
// temperatures over 25 degrees, a numbering sticker on every sample, and prints left
// from before the recording (placing the sample) in most sequences.
#pragma once

#include <string>
#include <vector>

#include "synth/thermal_scene.h"

namespace handar {

struct SimulatedUser {
  int id = 1;
  bool outdoor = false;
  double finger_c = 32, hand_c = 34;
  double dwell_s = 0.5;  // typical press length
  double pad_radius_mm = 5.5;
};

const std::vector<SimulatedUser>& SimulatedUsers();  // ids 1..8

enum class ProtocolAction { kTouch, kNoTouch };

// The sequence of one user, material and action, with its randomness drawn from seed.
ThermalSceneSpec ProtocolSequence(const SimulatedUser& user, const std::string& material,
                                  ProtocolAction action, uint64_t seed);

}  // namespace handar
