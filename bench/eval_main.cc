// `make eval`: finger counting and skin chrominance on the sign-digit photos.
//   eval_sign_digits [DIR] [--config FILE] [--misses]
#include <cstring>
#include <iomanip>
#include <iostream>

#include "app/config.h"
#include "bench/sign_digits_eval.h"
#include "core/errors.h"
#include "core/paths.h"

int main(int argc, char** argv) {
  std::string root = handar::DataPath("tests/data/sign-digits"), config_path;
  bool misses = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--config") && i + 1 < argc)
      config_path = argv[++i];
    else if (!std::strcmp(argv[i], "--misses"))
      misses = true;
    else
      root = argv[i];
  }
  try {
    const handar::Config config =
        config_path.empty() ? handar::Config{} : handar::LoadConfig(config_path);
    const auto counts = handar::EvaluateFingerCounts(root, config.features);
    std::cout << "extended-finger count on " << root << "\n"
              << "digit  fingers  exact   rate   found 0..5, 6+, none\n";
    for (int d = 0; d < 10; ++d) {
      std::cout << std::setw(5) << d << std::setw(9) << handar::ExtendedFingersOfDigit(d)
                << std::setw(4) << counts.exact[d] << "/" << std::left << std::setw(4)
                << counts.images[d] << std::right << std::fixed << std::setprecision(3)
                << std::setw(6) << counts.rate(d) << "  ";
      for (int k = 0; k < 8; ++k) std::cout << " " << std::setw(2) << counts.counts[d][k];
      std::cout << "\n";
    }
    std::cout << "all: " << counts.total_exact() << "/" << counts.total_images() << " = "
              << counts.overall_rate() << "\n";
    if (misses)
      for (const auto& m : counts.misses) std::cout << "  miss " << m << "\n";

    const auto chroma = handar::MeasureChroma(root, config.features);
    std::cout << "\nchrominance (eq. 1, +128), percentiles 1/5/50/95/99 %\n";
    auto row = [](const char* name, const std::array<double, 5>& p) {
      std::cout << std::left << std::setw(16) << name << std::right << std::setprecision(1);
      for (double v : p) std::cout << std::setw(7) << v;
      std::cout << "\n";
    };
    row("hand core Cb", chroma.skin_cb);
    row("hand core Cr", chroma.skin_cr);
    row("background Cb", chroma.background_cb);
    row("background Cr", chroma.background_cr);
    std::cout << std::setprecision(4) << "inside the skin box: hand core " << chroma.skin_in_box
              << ", background " << chroma.background_in_box << "\n";
  } catch (const handar::Error& e) {
    std::cerr << "eval: error: " << e.what() << "\n";
    return static_cast<int>(e.code());
  }
  return 0;
}
