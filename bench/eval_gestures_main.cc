// `make eval-gestures`: the five default gestures on the sign-digit photos, by the
// paper's protocol and by leave-one-out, with confusion matrices.
//   eval_gestures [DIR] [--config FILE] [--per-template N] [--misses] [--mosaic PNG] [--synth]
//                 [--none-templates RUNS] [--test-seed SEED] [--none-digits]
//                 [--template-runs RUNS] [--template-seed SEED] [--test-runs RUNS]
//                 [--none-test-runs RUNS] [--miss-mosaic PNG]
// --synth adds the synthetic-scene protocol (a few minutes); --none-templates sets how
// many runs of no-command shapes give it rejection templates (9; 0: none);
// --test-seed the first seed of the classified runs (5000; 3000 for validation runs);
// --none-digits adds the photos of digits 4 and 6-9 (no command) to both photo protocols
// as rejection templates and as photos that should get no command. --template-runs and
// --template-seed set the runs the synthetic templates come from (30 from 1000), --test-runs
// and --none-test-runs how many runs are classified (4 per command, 8 of other shapes);
// --miss-mosaic writes the templates and the misclassified synthetic frames, normalised.
#include <algorithm>
#include <cstring>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "app/config.h"
#include "bench/gesture_eval.h"
#include "core/errors.h"
#include "core/paths.h"

namespace {

// The templates (top, in store order) and the misclassified frames, 16 to a line, 0..255.
cv::Mat MissMosaic(const handar::SynthGestureResult& r) {
  constexpr int kColumns = 16;
  std::vector<cv::Mat> cells;
  for (const auto& t : r.templates) cells.push_back(t.image);
  const size_t template_lines = (cells.size() + kColumns - 1) / kColumns;
  cells.resize(template_lines * kColumns);
  for (const cv::Mat& m : r.miss_images) cells.push_back(m);
  const int size = r.templates.empty() ? 80 : r.templates[0].image.rows;
  const int lines = static_cast<int>((cells.size() + kColumns - 1) / kColumns);
  cv::Mat mosaic = cv::Mat::zeros(size * lines, size * kColumns, CV_8UC1);
  for (size_t k = 0; k < cells.size(); ++k) {
    if (cells[k].empty()) continue;
    const cv::Rect cell(size * static_cast<int>(k % kColumns),
                        size * static_cast<int>(k / kColumns), size, size);
    cells[k].convertTo(mosaic(cell), CV_8U, 255);
  }
  return mosaic;
}

}  // namespace

int main(int argc, char** argv) {
  std::string root = handar::DataPath("tests/data/sign-digits"), config_path, mosaic, miss_mosaic;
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
    else if (!std::strcmp(argv[i], "--template-runs") && i + 1 < argc)
      setup.template_runs = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--template-seed") && i + 1 < argc)
      setup.template_seed = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--test-runs") && i + 1 < argc)
      setup.test_runs = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--none-test-runs") && i + 1 < argc)
      setup.none_test_runs = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--miss-mosaic") && i + 1 < argc)
      miss_mosaic = argv[++i];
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
                << setup.test_frames << " frames per command classified in order, scores smoothed ("
                << "classifier.smoothing " << config.classifier.smoothing << ")\n"
                << r.confusion.Table() << "templates (fingers, thumb):";
      for (const auto& t : r.templates)
        std::cout << " " << t.name << " " << t.fingers << "/" << t.thumb;
      std::cout << "\nother hand shapes (" << setup.none_test_runs << " runs of "
                << setup.none_test_frames << " frames): " << r.none_labelled << "/" << r.none_frames
                << " frames labelled, " << r.none_commanded << "/" << r.none_frames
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
      // The skin tone is the seed's strongest single factor (the chrominance box).
      std::cout << "per seed (skin tone), gestures correct:";
      std::map<int, std::pair<int, int>> by_tone;
      for (const auto& [seed, n] : r.gesture_by_seed) {
        const int tone = r.skin_tone_of_seed.at(seed);
        std::cout << " " << seed << " (" << tone << ") " << n.first << "/" << n.second;
        by_tone[tone].first += n.first, by_tone[tone].second += n.second;
      }
      std::cout << "\nper skin tone, gestures correct:";
      for (const auto& [tone, n] : by_tone)
        std::cout << " " << tone << ": " << n.first << "/" << n.second;
      std::cout << "\nper seed, other shapes commanded:";
      for (const auto& [seed, n] : r.none_by_seed)
        std::cout << " " << seed << " " << n.first << "/" << n.second;
      std::cout << "\n";
      if (!miss_mosaic.empty()) cv::imwrite(miss_mosaic, MissMosaic(r));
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
