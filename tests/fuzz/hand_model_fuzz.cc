// Hand model files (--hand-model F, written by calibrate-hand).
#include "fuzz_target.h"
#include "vision/hand_model.h"

HANDAR_FUZZ_TARGET(hand_model) {
  const std::string path = handar::fuzz::WriteScratchFile("hand.json", data);
  handar::fuzz::ExpectAcceptedOrInputError([&] { handar::LoadHandModel(path); });
}
