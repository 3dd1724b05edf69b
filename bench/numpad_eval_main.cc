// `make eval-numpad`: the numpad experiment of Kurz 5.2.2 in simulation.
//   eval_numpad [--runs N] [--views N] [--seed S] [--user-sigma-mm F] [--detector-sigma-px F]
#include <iostream>
#include <string>

#include "bench/numpad_eval.h"
#include "core/errors.h"

int main(int argc, char** argv) {
  handar::NumpadEvalOptions options;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      const bool has_value = i + 1 < argc;
      if (arg == "--runs" && has_value) {
        options.runs = std::stoi(argv[++i]);
      } else if (arg == "--views" && has_value) {
        options.calibration_views = std::stoi(argv[++i]);
      } else if (arg == "--dump" && has_value) {
        options.dump_dir = argv[++i];
      } else if (arg == "--seed" && has_value) {
        options.seed = std::stoull(argv[++i]);
      } else if (arg == "--user-sigma-mm" && has_value) {
        options.user_sigma_mm = std::stod(argv[++i]);
      } else if (arg == "--detector-sigma-px" && has_value) {
        options.detector_sigma_px = std::stod(argv[++i]);
      } else {
        std::cerr << "usage: eval_numpad [--runs N] [--views N] [--seed S] [--user-sigma-mm F] "
                     "[--detector-sigma-px F]\n";
        return 2;
      }
    }
    std::cout << handar::FormatNumpadResult(handar::EvaluateNumpad(options));
  } catch (const handar::Error& e) {
    std::cerr << "eval_numpad: error: " << e.what() << "\n";
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::cerr << "eval_numpad: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
