// The config file: every stage's Params under one section each, as JSON. Missing keys
// keep their defaults; an unknown key or an out-of-range value is an InputError
// naming "section.key". `handar config --dump` prints the defaults.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "contacts/contact_mapper.h"
#include "contacts/warm_regions.h"
#include "app/command_mapper.h"
#include "app/hand_occluder.h"
#include "app/render_params.h"
#include "gesture/gesture_classifier.h"
#include "gesture/hand_template.h"
#include "io/capture_params.h"
#include "synth/scene_generator.h"
#include "vision/camera_calibration.h"
#include "thermal/kurz_detector.h"
#include "thermal/touch_detector.h"
#include "vision/fingertip_tracker.h"
#include "vision/hand_features.h"
#include "vision/hand_pose.h"

namespace handar {

struct Config {
  HandFeatureParams features;
  FingertipTrackerParams tracker;
  HandTemplateParams hand_template;
  GestureClassifierParams classifier;
  CaptureParams camera;
  SynthParams synth;
  HandPoseParams pose;
  ChessboardParams calibration;
  TouchDetectorParams touch;
  KurzDetectorParams kurz;
  WarmRegionParams contact_regions;
  ContactParams contacts;
  CommandMapperParams commands;
  RenderParams render;
  HandOccluderParams occlusion;
};

// Visits (section name, Params&) for every section of the config, in file order.
template <class Self, class F>
void ForEachSection(Self& config, F&& f) {
  f("features", config.features);
  f("skin", config.features.skin);
  f("background", config.features.background);
  f("hand_colour", config.features.colour);
  f("faces", config.features.faces);
  f("hand_map", config.features.map);
  f("hands", config.features.hands);
  f("fingertips", config.features.fingertips);
  f("identity", config.features.identity);
  f("tracker", config.tracker);
  f("template", config.hand_template);
  f("classifier", config.classifier);
  f("camera", config.camera);
  f("synth", config.synth);
  f("pose", config.pose);
  f("calibration", config.calibration);
  f("touch", config.touch);
  f("kurz", config.kurz);
  f("contact_regions", config.contact_regions);
  f("contacts", config.contacts);
  f("commands", config.commands);
  f("render", config.render);
  f("occlusion", config.occlusion);
}

Config LoadConfig(const std::string& path);  // throws InputError
nlohmann::json ConfigToJson(const Config& config);
Config ConfigFromJson(const nlohmann::json& json, const std::string& origin);

}  // namespace handar
