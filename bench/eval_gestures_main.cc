// `make eval-gestures`: the five default gestures on the sign-digit photos, by the
// paper's protocol and by leave-one-out, with confusion matrices.
//   eval_gestures [DIR] [--config FILE] [--per-template N] [--misses] [--mosaic PNG] [--synth]
//                 [--none-templates RUNS] [--test-seed SEED] [--none-digits]
// --synth adds the synthetic-scene protocol (a few minutes); --none-templates sets how
// many runs of no-command shapes give it rejection templates (default 0: none);
// --test-seed the first seed of the classified runs (5000; 3000 for validation runs);
// --none-digits adds the photos of digits 4 and 6-9 (no command) to both photo protocols
// as rejection templates and as photos that should get no command.
#include <algorithm>
#include <cstring>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "app/config.h"
#include "bench/gesture_eval.h"
#include "core/errors.h"
#include "core/paths.h"

int main(int argc, char** argv) {
  std::string root = handar::DataPath("tests/data/sign-digits"), config_path, mosaic;
  bool misses = false, synth = false, none_digits = false;
  int per_template = 6;
  handar::SynthGestureSetup setup;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--config") && i + 1 < argc)
      config_path = argv[++i];
    else if (!std::strcmp(argv[i], "--per-template") && i + 1 < argc)
      per_template = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--mosaic") && i + 1 < argc)
      mosaic = argv[++i];
    else if (!std::strcmp(argv[i], "--none-templates") && i + 1 < argc)
      setup.none_template_runs = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--test-seed") && i + 1 < argc)
      setup.test_seed = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--none-digits"))
      none_digits = true;
    else if (!std::strcmp(argv[i], "--synth"))
      synth = true;
    else if (!std::strcmp(argv[i], "--misses"))
      misses = true;
    else
      root = argv[i];
  }
  try {
    const handar::Config config =
        config_path.empty() ? handar::Config{} : handar::LoadConfig(config_path);
    const auto samples = handar::LoadGestureSamples(root, config.features, config.hand_template);
    if (!mosaic.empty()) cv::imwrite(mosaic, handar::SampleMosaic(samples));
    const auto none =
        none_digits ? handar::LoadNoCommandSamples(root, config.features, config.hand_template)
                    : std::vector<handar::GestureSample>{};
    const auto paper = handar::PaperProtocol(samples, per_template, config.classifier, none);
    std::cout << "paper protocol: templates from the first " << per_template
              << " photos of each command, the rest classified\n"
              << paper.Table();
    if (misses)
      for (const auto& m : paper.misses) std::cout << "  miss " << m << "\n";
    const auto loo = handar::LeaveOneOut(samples, per_template, config.classifier, none);
    std::cout << "\nleave-one-out: templates of " << per_template
              << " photos each from all other photos\n"
              << loo.Table();
    if (misses)
      for (const auto& m : loo.misses) std::cout << "  miss " << m << "\n";
    if (synth) {
      setup.backgrounds = {handar::DataPath("assets/backgrounds/board.jpg"),
                           handar::DataPath("assets/backgrounds/starry_night.jpg")};
      const auto r = handar::SynthGestureProtocol(config.features, config.hand_template,
                                                  config.classifier, setup);
      std::cout << "\nsynthetic scenes: " << setup.template_runs << " templates per command ("
                << setup.template_runs << " runs, " << setup.per_template << " frames each), "
                << r.none_templates << " \"none\" templates (" << setup.none_template_runs
                << " runs of no-command shapes); " << setup.test_runs << " other runs of "
                << setup.test_frames << " frames per command classified\n"
                << r.confusion.Table() << "other hand shapes (" << setup.none_test_runs
                << " runs of " << setup.none_test_frames << " frames): " << r.none_labelled << "/"
                << r.none_frames << " frames labelled, " << r.none_commanded << "/" << r.none_frames
                << " with a debounced command active (";
      for (size_t k = 0; k < r.none_by_shape.size(); ++k)
        std::cout << (k ? ", " : "") << r.none_by_shape[k].first << " "
                  << r.none_by_shape[k].second.first << "/" << r.none_by_shape[k].second.second;
      std::cout << ")\nno hand (background photos): " << r.empty_labelled << "/" << r.empty_frames
                << " frames labelled\n";
      auto percentiles = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        std::ostringstream out;
        for (double q : {0.02, 0.1, 0.5, 0.9, 0.98})
          out << " " << (v.empty() ? 0.0 : v[std::min(v.size() - 1, size_t(q * v.size()))]);
        return out.str();
      };
      std::cout << "score percentiles 2/10/50/90/98 %: gestures" << percentiles(r.gesture_scores)
                << "; other shapes" << percentiles(r.none_scores) << "\n";
      if (misses) {
        for (const auto& m : r.confusion.misses) std::cout << "  miss " << m << "\n";
        for (const auto& m : r.none_misses) std::cout << "  commanded " << m << "\n";
      }
    }
  } catch (const handar::Error& e) {
    std::cerr << "eval: error: " << e.what() << "\n";
    return static_cast<int>(e.code());
  }
  return 0;
}
