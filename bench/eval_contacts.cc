// Contact maps on simulated captures (make eval-contacts): many grasped-teapot captures
// (seeds, print counts and sizes, object orientation and camera placement drawn per
// capture), each mapped by the same pipeline as `handar contacts`, scored against the
// prints: precision, recall and the 3D error of matched contacts, per material and over all.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/config.h"
#include "app/contact_pipeline.h"
#include "synth/contact_capture.h"

namespace {

void PrintRow(const std::string& name, int captures, const handar::ContactScore& s) {
  std::printf("%-14s %9d %7d %7d %4d %4d %9.3f %7.3f %10.2f\n", name.c_str(), captures,
              s.true_positives + s.false_negatives, s.true_positives, s.false_positives,
              s.false_negatives, s.Precision(), s.Recall(), s.MedianErrorMm());
}

}  // namespace

int main(int argc, char** argv) {
  handar::Config config;
  int captures = 60;
  bool verbose = false;
  uint64_t first_seed = 1000;
  std::vector<std::string> materials = {"ceramic", "pvc", "glass"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--captures" && i + 1 < argc) {
      captures = std::atoi(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      first_seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--config" && i + 1 < argc) {
      config = handar::LoadConfig(argv[++i]);
    } else if (a == "--verbose") {
      verbose = true;
    } else if (a == "--materials" && i + 1 < argc) {
      materials.clear();
      std::string list = argv[++i];
      for (size_t start = 0; start <= list.size();) {
        const size_t comma = std::min(list.find(',', start), list.size());
        materials.push_back(list.substr(start, comma - start));
        start = comma + 1;
      }
    } else {
      std::fprintf(stderr,
                   "usage: eval_contacts [--captures N] [--seed S] [--materials a,b] [--verbose] "
                   "[--config FILE]\n");
      return 2;
    }
  }
  const handar::GltfModel teapot = handar::MakeContactTeapot();
  handar::ContactPipeline pipeline(teapot, config.contact_regions, config.contacts);
  std::printf("%-14s %9s %7s %7s %4s %4s %9s %7s %10s\n", "material", "captures", "prints", "TP",
              "FP", "FN", "precision", "recall", "median mm");
  handar::ContactScore all;
  std::vector<double> p90;
  const auto start = std::chrono::steady_clock::now();
  for (size_t m = 0; m < materials.size(); ++m) {
    handar::ContactScore score;
    for (int c = 0; c < captures; ++c) {
      handar::ContactCaptureSpec spec;
      spec.seed = first_seed + m * 100000 + static_cast<uint64_t>(c);
      spec.material = materials[m];
      spec.min_prints = 1;
      spec.max_prints = 8;
      const handar::ContactCapture capture = handar::SimulateContactCapture(spec, &teapot);
      std::vector<handar::ContactView> views;
      for (size_t k = 0; k < capture.cameras.size(); ++k)
        views.push_back({"cam" + std::to_string(k), capture.cameras[k], [&] {
                           cv::Mat celsius;
                           capture.frames[k][0].convertTo(celsius, CV_32F, 0.01, -273.15);
                           return celsius;
                         }()});
      const handar::ContactMapResult result = pipeline.Run(views);
      const handar::ContactScore s =
          handar::ScoreContacts(capture.prints, result.contacts, config.contacts.merge_mm);
      if (s.false_positives || s.false_negatives) {
        std::fprintf(stderr, "seed %llu (%s): %d prints, %d FP, %d FN\n",
                     static_cast<unsigned long long>(spec.seed), spec.material.c_str(),
                     static_cast<int>(capture.prints.size()), s.false_positives, s.false_negatives);
        if (verbose) {
          for (const handar::ContactPrintTruth& p : capture.prints) {
            double nearest = 1e9;
            for (const handar::Contact& found : result.contacts)
              nearest = std::min(nearest, (found.best.position_mm - p.position_mm).norm());
            std::fprintf(
                stderr,
                "  print r %.1f mm rise %.2f K dwell %.1f age %.1f seen by %zu: nearest %.1f mm\n",
                p.radius_mm, p.peak_rise_c, p.dwell_s, p.age_s, p.seen_by.size(), nearest);
          }
          for (const handar::ContactViewReport& v : result.views)
            std::fprintf(
                stderr,
                "  %s: %d regions, %d mapped, rejected %d outside %d occluded %d grazing %d size\n",
                v.name.c_str(), v.regions, v.mapped, v.rejected.outside_object, v.rejected.occluded,
                v.rejected.grazing, v.rejected.size);
        }
      }
      score.Add(s);
    }
    PrintRow(materials[m], captures, score);
    all.Add(score);
  }
  PrintRow("all", captures * static_cast<int>(materials.size()), all);
  std::vector<double> sorted = all.errors_mm;
  std::sort(sorted.begin(), sorted.end());
  if (!sorted.empty())
    std::printf("matched error: 90th percentile %.2f mm, max %.2f mm; %.1f s\n",
                sorted[sorted.size() * 9 / 10], sorted.back(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}
