// `handar eval-gestures`: a template store against synthetic right hands over a pool of
// background photos (docs/gestures.md, "Out of the box"). Each run is one seed, one
// gesture (the five commands, or "none": hand shapes that give no command), one photo of
// the pool and one skin tone, rendered in process. Two protocols over the same frames:
// frame by frame (each frame classified on its own as `handar classify` does, no
// smoothing), and the live pipeline (app/ar_pipeline: hands' roles, smoothing, debounce),
// counted from frame --settle of a run, the command's start being latency, not error; and
// the latency: per seed, a run of one command after another (`synth --gesture cycle`), the
// frames from each change to the new command's start through the live pipeline.
// Writes OUT/summary.json and OUT/table.md.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "app/ar_pipeline.h"
#include "app/cli_common.h"
#include "app/json_out.h"
#include "app/pool_runs.h"
#include "core/atomic_file.h"
#include "core/paths.h"
#include "synth/background_pool.h"
#include "synth/hand_pose.h"
#include "synth/scene_generator.h"

namespace handar {
namespace {

struct EvalGesturesOptions {
  std::vector<std::string> backgrounds;
  std::string seeds = "500-519";
  int frames = 40, settle = 10;
  int latency_frames = 150;  // frames of each seed's run of one command after another
  std::vector<std::string> gestures;
  std::string templates, baseline_templates, out, hand_model;
};

// The five commands the generator shows (synth/hand_pose.h), then the no-command shapes.
const std::vector<std::string>& GestureKinds() {
  static const std::vector<std::string> kinds = [] {
    std::vector<std::string> k = GestureNames();
    k.push_back(kNoGestureName);
    return k;
  }();
  return kinds;
}

// Frames of one group under one store and one protocol.
struct GestureTally {
  int command_frames = 0, right = 0;      // frames showing a command; labelled with it
  int none_frames = 0, commanded = 0;     // frames showing no command; given one anyway
  void Add(const GestureTally& t) {
    command_frames += t.command_frames, right += t.right;
    none_frames += t.none_frames, commanded += t.commanded;
  }
  void Count(const std::optional<std::string>& truth, const std::optional<std::string>& label) {
    if (truth) {
      ++command_frames;
      right += label == truth;
    } else {
      ++none_frames;
      commanded += label.has_value();
    }
  }
};

// Per store: frame by frame, and through the live pipeline.
struct StoreTally {
  GestureTally frame, live;
  std::map<std::string, std::map<std::string, int>> confusion;  // truth -> frame label -> n
  std::map<std::string, int> unusable;  // frame by frame: why there was no usable hand
  std::map<std::string, int> sides;     // frame by frame: the gesture hand's side
  int as_marker = 0;  // live: frames with a marker hand and no gesture hand
  int live_frames() const { return live.command_frames + live.none_frames; }
  void Add(const StoreTally& t) {
    for (const auto& [side, n] : t.sides) sides[side] += n;
    as_marker += t.as_marker;
    frame.Add(t.frame);
    live.Add(t.live);
    for (const auto& [why, n] : t.unusable) unusable[why] += n;
    for (const auto& [truth, row] : t.confusion)
      for (const auto& [label, n] : row) confusion[truth][label] += n;
  }
};

// A store judged, and its name in the summary ("templates", "baseline").
struct StoreUnderTest {
  std::string name;
  TemplateStore store;
};

std::vector<StoreTally> EvaluateGestureRun(const SynthParams& params, uint64_t seed,
                                           const EvalGesturesOptions& options,
                                           const Config& config, const HandModel& model,
                                           const std::vector<StoreUnderTest>& stores) {
  SceneGenerator generator(params, seed);
  const CameraModel camera = CameraOf(generator.camera());
  HandFeatureExtractor extractor(config.features);
  std::vector<std::unique_ptr<GestureClassifier>> classifiers;
  std::vector<std::unique_ptr<HandNormalizer>> normalizers;
  std::vector<std::unique_ptr<ArPipeline>> pipelines;
  for (const StoreUnderTest& s : stores) {
    classifiers.push_back(std::make_unique<GestureClassifier>(config.classifier, s.store));
    normalizers.push_back(std::make_unique<HandNormalizer>(s.store.params()));
    pipelines.push_back(std::make_unique<ArPipeline>(config, model, camera, s.store, 1.0));
  }
  std::vector<StoreTally> tallies(stores.size());
  cv::Mat bgr, mask;
  FrameTruth truth;
  std::vector<Hand> hands;
  GestureInput input;
  GestureScores scores;
  Frame frame;
  for (int i = 0; i < options.frames; ++i) {
    generator.Render(i, &bgr, &mask, &truth);
    const HandTruth& hand = truth.hands.front();
    const std::optional<std::string> shown =
        hand.gesture.empty() ? std::nullopt : std::optional<std::string>(hand.gesture);
    extractor.Process(bgr, &hands);
    frame.image = bgr;
    frame.t = truth.t;
    frame.index = i;
    for (size_t s = 0; s < stores.size(); ++s) {
      pipelines[s]->Process(frame);
      if (!hand.in_view) continue;
      const std::optional<std::string> why =
          MakeGestureInput(hands, bgr, normalizers[s].get(), &input);
      if (why) ++tallies[s].unusable[*why];
      if (const Hand* h = GestureHand(hands)) ++tallies[s].sides[std::string(HandSideName(h->side))];
      classifiers[s]->Classify(input, &scores);
      StoreTally& t = tallies[s];
      t.frame.Count(shown, scores.label);
      ++t.confusion[shown.value_or("none")][scores.label.value_or("(no command)")];
      if (i < options.settle) continue;
      t.live.Count(shown, pipelines[s]->active_gesture());
      t.as_marker += pipelines[s]->marker_hand() != nullptr && !pipelines[s]->gesture_hand();
    }
  }
  return tallies;
}

// One command after another (`synth --gesture cycle`) through the live pipeline. For each
// change, the frames from its first frame (the hand starts to change) and from the first
// frame that shows the new shape whole (its label) to the first frame on which the new
// command is active; -1 when it never starts before the next change.
struct Latency {
  int from_change = -1, from_shape = -1;
};

std::vector<std::vector<Latency>> GestureLatencies(const SynthParams& params, uint64_t seed,
                                                   int frames, const Config& config,
                                                   const HandModel& model,
                                                   const std::vector<StoreUnderTest>& stores) {
  SceneGenerator generator(params, seed);
  const CameraModel camera = CameraOf(generator.camera());
  std::vector<std::unique_ptr<ArPipeline>> pipelines;
  for (const StoreUnderTest& s : stores)
    pipelines.push_back(std::make_unique<ArPipeline>(config, model, camera, s.store, 1.0));
  std::vector<std::vector<Latency>> latencies(stores.size());
  std::vector<bool> waiting(stores.size(), false);
  cv::Mat bgr, mask;
  FrameTruth truth;
  Frame frame;
  std::string label, target;  // the last label shown; the command changed to
  int last_labelled = -1, change = -1, shape = -1;
  for (int i = 0; i < frames; ++i) {
    generator.Render(i, &bgr, &mask, &truth);
    const std::string& shown = truth.hands.front().gesture;
    if (!shown.empty()) {
      if (!label.empty() && shown != label) {
        change = last_labelled + 1, shape = i;
        target = shown;
        for (size_t s = 0; s < stores.size(); ++s) {
          if (waiting[s]) latencies[s].push_back({});  // the last one never started
          waiting[s] = true;
        }
      }
      label = shown;
      last_labelled = i;
    }
    frame.image = bgr;
    frame.t = truth.t;
    frame.index = i;
    for (size_t s = 0; s < stores.size(); ++s) {
      pipelines[s]->Process(frame);
      if (waiting[s] && pipelines[s]->active_gesture() == target) {
        latencies[s].push_back({i - change, std::max(0, i - shape)});
        waiting[s] = false;
      }
    }
  }
  for (size_t s = 0; s < stores.size(); ++s)
    if (waiting[s]) latencies[s].push_back({});
  return latencies;
}

struct LatencySummary {
  int changes = 0, started = 0;
  double median_change = -1, p90_change = -1, median_shape = -1, p90_shape = -1;
};

LatencySummary SummariseLatency(const std::vector<Latency>& latencies) {
  LatencySummary l;
  std::vector<double> change, shape;
  for (const Latency& f : latencies)
    if (f.from_change >= 0) change.push_back(f.from_change), shape.push_back(f.from_shape);
  l.changes = static_cast<int>(latencies.size());
  l.started = static_cast<int>(change.size());
  if (!change.empty()) {
    l.median_change = Median(change), l.p90_change = Percentile(change, 0.9);
    l.median_shape = Median(shape), l.p90_shape = Percentile(shape, 0.9);
  }
  return l;
}

nlohmann::ordered_json GestureTallyJson(const GestureTally& t) {
  return {{"command_frames", t.command_frames},
          {"right", RoundTo(Percent(t.right, t.command_frames) / 100, 0.0001)},
          {"none_frames", t.none_frames},
          {"given_a_command", RoundTo(Percent(t.commanded, t.none_frames) / 100, 0.0001)}};
}

void GestureRows(const std::string& what, const std::map<std::string, StoreTally>& groups,
                 std::ostringstream* table) {
  *table << "\n| " << what
         << " | command frames | right, frame by frame | right, live | no-command frames | "
            "given a command, frame by frame | given a command, live |\n"
            "|---|---|---|---|---|---|---|\n";
  char line[320];
  for (const auto& [name, t] : groups) {
    std::snprintf(line, sizeof line, "| %s | %d | %.1f %% | %.1f %% | %d | %.1f %% | %.1f %% |\n",
                  name.c_str(), t.frame.command_frames,
                  Percent(t.frame.right, t.frame.command_frames),
                  Percent(t.live.right, t.live.command_frames), t.frame.none_frames,
                  Percent(t.frame.commanded, t.frame.none_frames),
                  Percent(t.live.commanded, t.live.none_frames));
    *table << line;
  }
}

void ConfusionRows(const StoreTally& t, std::ostringstream* table) {
  std::vector<std::string> labels;
  for (const std::string& kind : GestureKinds())
    if (kind != "none") labels.push_back(kind);
  labels.push_back("(no command)");
  *table << "\n| shown \\ labelled, frame by frame |";
  for (const std::string& l : labels) *table << " " << l << " |";
  *table << "\n|---|";
  for (size_t k = 0; k < labels.size(); ++k) *table << "---|";
  *table << "\n";
  for (const auto& [truth, row] : t.confusion) {
    *table << "| " << truth << " |";
    for (const std::string& l : labels) {
      const auto it = row.find(l);
      *table << " " << (it == row.end() ? 0 : it->second) << " |";
    }
    *table << "\n";
  }
}

int RunEvalGestures(const EvalGesturesOptions& options, const Config& config) {
  const std::vector<std::string> photos = ResolveBackgrounds(options.backgrounds);
  const auto [first_seed, last_seed] = ParseSeedRange(options.seeds, "eval-gestures");
  if (options.frames < 1) throw InputError("eval-gestures: --frames must be at least 1");
  if (options.latency_frames < 0)
    throw InputError("eval-gestures: --latency-frames must be 0 or more");
  if (options.settle < 0 || options.settle >= options.frames)
    throw InputError("eval-gestures: --settle must be at least 0 and less than --frames");
  for (const std::string& g : options.gestures)
    if (std::find(GestureKinds().begin(), GestureKinds().end(), g) == GestureKinds().end())
      throw InputError("eval-gestures: --gesture must be zoom_in, zoom_out, rotate_x, "
                       "rotate_y, rotate_z or none (got '" + g + "')");
  std::vector<StoreUnderTest> stores;
  const std::string first = options.templates.empty() ? DataPath("templates") : options.templates;
  stores.push_back({"templates", TemplateStore::Load(first)});
  if (!options.baseline_templates.empty())
    stores.push_back({"baseline", TemplateStore::Load(options.baseline_templates)});
  const HandModel model = LoadHandModel(options.hand_model);
  CreateOutputDirectory(options.out);

  std::vector<std::map<std::string, StoreTally>> by_gesture(stores.size()), by_tone(stores.size()),
      by_photo(stores.size());
  std::vector<StoreTally> all(stores.size());
  const bool progress = isatty(STDERR_FILENO) != 0;
  const std::vector<PoolRun> pool =
      PoolRuns(photos, first_seed, last_seed, options.gestures.empty() ? GestureKinds()
                                                                        : options.gestures);
  int done = 0;
  for (const PoolRun& run : pool) {
    SynthParams params = PoolRunParams(config.synth, run);
    params.sequence = "smooth";
    params.gesture = run.sequence;
    const std::vector<StoreTally> r =
        EvaluateGestureRun(params, run.seed, options, config, model, stores);
    for (size_t s = 0; s < stores.size(); ++s) {
      all[s].Add(r[s]);
      by_gesture[s][run.sequence].Add(r[s]);
      by_tone[s]["type " + std::to_string(run.skin_tone)].Add(r[s]);
      by_photo[s][run.photo_name].Add(r[s]);
    }
    if (progress) std::cerr << "\reval-gestures: run " << ++done << "/" << pool.size() << std::flush;
  }
  if (progress) std::cerr << "\n";
  std::vector<std::vector<Latency>> latencies(stores.size());
  if (options.latency_frames > 0)
    for (const PoolRun& run : PoolRuns(photos, first_seed, last_seed, {"cycle"})) {
      SynthParams params = PoolRunParams(config.synth, run);
      params.sequence = "smooth";
      params.gesture = "cycle";
      const auto l =
          GestureLatencies(params, run.seed, options.latency_frames, config, model, stores);
      for (size_t s = 0; s < stores.size(); ++s)
        latencies[s].insert(latencies[s].end(), l[s].begin(), l[s].end());
    }

  nlohmann::ordered_json summary = {{"seeds", options.seeds},
                                    {"frames_per_run", options.frames},
                                    {"settle_frames", options.settle},
                                    {"runs", pool.size()},
                                    {"photos", photos.size()}};
  std::vector<LatencySummary> latency;
  for (const std::vector<Latency>& l : latencies) latency.push_back(SummariseLatency(l));
  std::ostringstream table;
  for (size_t s = 0; s < stores.size(); ++s) {
    nlohmann::ordered_json& j = summary[stores[s].name];
    j["store"] = s == 0 ? first : options.baseline_templates;
    j["frame_by_frame"] = GestureTallyJson(all[s].frame);
    j["live"] = GestureTallyJson(all[s].live);
    j["no_usable_hand"] = all[s].unusable;
    j["gesture_hand_side"] = all[s].sides;
    j["live_frames"] = all[s].live_frames();
    j["live_taken_as_marker"] = all[s].as_marker;
    const LatencySummary& l = latency[s];
    j["latency"] = {{"changes", l.changes},
                    {"started", l.started},
                    {"median_frames_from_change", l.median_change},
                    {"p90_frames_from_change", l.p90_change},
                    {"median_frames_from_shape", l.median_shape},
                    {"p90_frames_from_shape", l.p90_shape}};
    for (const auto& [name, t] : by_gesture[s]) {
      j["by_gesture"][name]["frame_by_frame"] = GestureTallyJson(t.frame);
      j["by_gesture"][name]["live"] = GestureTallyJson(t.live);
    }
  }
  std::map<std::string, StoreTally> overall = {{"templates", all[0]}};
  if (stores.size() > 1) overall["baseline: " + options.baseline_templates] = all[1];
  GestureRows("store", overall, &table);
  GestureRows("gesture shown", by_gesture[0], &table);
  GestureRows("skin tone", by_tone[0], &table);
  GestureRows("background", by_photo[0], &table);
  ConfusionRows(all[0], &table);
  table << "\n| no usable hand, frame by frame | frames |\n|---|---|\n";
  for (const auto& [why, n] : all[0].unusable) table << "| " << why << " | " << n << " |\n";
  table << "\n| the gesture hand's side, frame by frame | frames |\n|---|---|\n";
  for (const auto& [side, n] : all[0].sides) table << "| " << side << " | " << n << " |\n";
  table << "\nLive: " << all[0].as_marker << " of " << all[0].live_frames()
        << " frames took the lone right hand for the marker.\n";
  if (options.latency_frames > 0) {
    table << "\n| latency, live: frames to the new command | changes | started | median from "
             "the change | p90 | median from the new shape | p90 |\n|---|---|---|---|---|---|---|\n";
    for (size_t s = 0; s < stores.size(); ++s) {
      const LatencySummary& l = latency[s];
      char line[200];
      std::snprintf(line, sizeof line, "| %s | %d | %d | %.1f | %.1f | %.1f | %.1f |\n",
                    stores[s].name.c_str(), l.changes, l.started, l.median_change, l.p90_change,
                    l.median_shape, l.p90_shape);
      table << line;
    }
  }
  const std::filesystem::path out(options.out);
  WriteFileAtomically((out / "summary.json").string(), summary.dump(2) + "\n");
  WriteFileAtomically((out / "table.md").string(), table.str());
  std::cout << table.str();
  return 0;
}

}  // namespace

void AddEvalGesturesCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<EvalGesturesOptions>();
  CLI::App* command = AddCommand(
      app, "eval-gestures",
      "a template store against synthetic right hands over a pool of photos", common,
      exit_code, [options](const Config& config) { return RunEvalGestures(*options, config); });
  command->add_option("--templates", options->templates,
                      "template store directory (default: the shipped store, templates/)");
  command->add_option("--baseline-templates", options->baseline_templates,
                      "a second store judged over the same frames");
  command->add_option("--background", options->backgrounds,
                      "background photo(s) or folder(s) of photos (default: assets/backgrounds)");
  command->add_option("--seeds", options->seeds, "seed or FIRST-LAST (default 500-519)");
  command->add_option("--frames", options->frames, "frames per run (default 40)");
  command->add_option("--settle", options->settle,
                      "frames of each run the live protocol does not count (default 10)");
  command->add_option("--latency-frames", options->latency_frames,
                      "frames of each seed's run of one command after another, for the "
                      "latency (default 150; 0: none)");
  command->add_option("--gesture", options->gestures,
                      "gesture(s) shown (default: zoom_in zoom_out rotate_x rotate_y rotate_z "
                      "none)");
  command->add_option("--out", options->out, "folder for summary.json and table.md")->required();
  AddHandModelOption(command, &options->hand_model);
}

}  // namespace handar
