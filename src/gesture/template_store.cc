#include "gesture/template_store.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/atomic_file.h"
#include "core/errors.h"

namespace handar {
namespace fs = std::filesystem;

TemplateStore TemplateStore::Empty(const std::string& dir, const HandTemplateParams& params) {
  TemplateStore store;
  store.dir_ = dir;
  store.params_ = params;
  return store;
}

TemplateStore TemplateStore::LoadOrEmpty(const std::string& dir, const HandTemplateParams& params) {
  return fs::exists(fs::path(dir) / "index.json") ? Load(dir) : Empty(dir, params);
}

TemplateStore TemplateStore::Load(const std::string& dir) {
  const std::string index_path = (fs::path(dir) / "index.json").string();
  std::ifstream in(index_path);
  if (!in) throw InputError(index_path + ": cannot open the template index");
  nlohmann::json index;
  try {
    index = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(index_path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  TemplateStore store;
  store.dir_ = dir;
  try {
    if (index.contains("params")) ParamsFromJson(index.at("params"), "template", &store.params_);
  } catch (const Error& e) {
    throw InputError(index_path + ": " + e.what());
  }
  try {
    for (const auto& entry : index.at("templates")) {
      GestureTemplate t;
      t.name = entry.at("name").get<std::string>();
      t.file = entry.at("file").get<std::string>();
      t.frames = entry.at("frames").get<int>();
      if (entry.contains("fingers")) t.fingers = entry.at("fingers").get<int>();
      if (entry.contains("thumb")) t.thumb = entry.at("thumb").get<bool>() ? 1 : 0;
      if (entry.contains("solidity")) t.solidity = entry.at("solidity").get<double>();
      if (entry.contains("solidity") && !(t.solidity >= 0 && t.solidity <= 1))
        throw InputError(index_path + ": " + t.file + ": solidity must be 0..1");
      if (t.name.empty() || t.file.empty() || t.file.find('/') != std::string::npos || t.frames < 1)
        throw InputError(index_path + ": an entry has an empty name, a bad file name or no frames");
      if (t.fingers < -1 || t.fingers > kMaxFingertips)
        throw InputError(index_path + ": " + t.file + ": fingers must be 0.." +
                         std::to_string(kMaxFingertips));
      const std::string image_path = (fs::path(dir) / t.file).string();
      // Checked first: OpenCV would log its own warning for a missing file.
      std::error_code ec;
      if (!fs::is_regular_file(image_path, ec)) throw InputError(image_path + ": missing");
      const cv::Mat png = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
      if (png.empty()) throw InputError(image_path + ": missing or not an image");
      if (png.rows != store.params_.size || png.cols != store.params_.size)
        throw InputError(image_path + ": " + std::to_string(png.cols) + "x" +
                         std::to_string(png.rows) + ", the index says " +
                         std::to_string(store.params_.size));
      png.convertTo(t.image, CV_32F, 1.0 / 255);
      store.templates_.push_back(std::move(t));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(index_path + ": malformed template index (" + std::string(e.what()) + ")");
  }
  return store;
}

int TypicalFingerCount(std::vector<int> counts) {
  if (counts.empty()) return -1;
  std::nth_element(counts.begin(), counts.begin() + counts.size() / 2, counts.end());
  return counts[counts.size() / 2];
}

void TemplateAverager::Add(const GestureInput& input) {
  if (input.normalized.empty()) return;
  if (sum_.empty()) sum_ = cv::Mat::zeros(input.normalized.size(), CV_32F);
  sum_ += input.normalized;
  counts_.push_back(input.fingers);
  if (input.thumb >= 0) thumbs_ += input.thumb, ++thumbs_known_;
  if (input.solidity >= 0) solidity_sum_ += input.solidity, ++solidity_known_;
}

GestureTemplate TemplateAverager::Make(const std::string& name, const std::string& file) const {
  if (counts_.empty()) throw InputError("template '" + name + "': no frames to average");
  GestureTemplate t;
  t.name = name;
  t.file = file;
  t.frames = frames();
  t.image = sum_ / static_cast<double>(frames());
  t.fingers = TypicalFingerCount(counts_);
  t.thumb = thumbs_known_ ? (2 * thumbs_ > thumbs_known_ ? 1 : 0) : -1;
  t.solidity = solidity_known_ ? solidity_sum_ / solidity_known_ : -1;
  return t;
}

std::string TemplateStore::Add(const std::string& name, const cv::Mat& image, int frames,
                               int fingers) {
  return Add(GestureTemplate{name, {}, frames, image, fingers});
}

std::string TemplateStore::Add(GestureTemplate made) {
  // The name becomes a file name inside the store: no separators, no leading dot.
  const std::string& name = made.name;
  const bool plain_name =
      !name.empty() && name[0] != '.' && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      });
  if (!plain_name)
    throw InputError("template name '" + name +
                     "': use letters, digits, '_', '-' and '.' only (it names the PNG file)");
  CreateOutputDirectory(dir_);
  std::string file;
  for (int k = 1;; ++k) {
    file = made.name + "_" + std::to_string(k) + ".png";
    bool taken = fs::exists(fs::path(dir_) / file);
    for (const GestureTemplate& t : templates_) taken = taken || t.file == file;
    if (!taken) break;
  }
  cv::Mat png;
  made.image.convertTo(png, CV_8U, 255);
  std::vector<uchar> bytes;
  cv::imencode(".png", png, bytes);
  WriteFileAtomically((fs::path(dir_) / file).string(), std::string(bytes.begin(), bytes.end()));
  made.file = file;
  made.image = made.image.clone();
  templates_.push_back(std::move(made));
  WriteIndex();
  return file;
}

void TemplateStore::WriteIndex() const {
  nlohmann::ordered_json index;
  index["params"] = ParamsToJson(params_);
  index["templates"] = nlohmann::ordered_json::array();
  for (const GestureTemplate& t : templates_) {
    nlohmann::ordered_json entry = {{"name", t.name}, {"file", t.file}, {"frames", t.frames}};
    if (t.fingers >= 0) entry["fingers"] = t.fingers;
    if (t.thumb >= 0) entry["thumb"] = t.thumb == 1;
    // Three decimals: a difference that small moves a score by far less than 0.001.
    if (t.solidity >= 0) entry["solidity"] = std::round(t.solidity * 1000) / 1000;
    index["templates"].push_back(entry);
  }
  WriteFileAtomically((fs::path(dir_) / "index.json").string(), index.dump(2) + "\n");
}

}  // namespace handar
