#include "app/events.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/json_out.h"
#include "core/errors.h"

namespace handar {
namespace {

class StdoutSink : public EventSink {
 public:
  void Write(const std::string& line) override { std::cout << line << '\n' << std::flush; }
};

class FileSink : public EventSink {
 public:
  explicit FileSink(const std::string& path) : path_(path), partial_(path + ".partial") {
    out_.open(partial_, std::ios::trunc);
    if (!out_) throw RuntimeFailure(partial_ + ": cannot write the events file");
  }
  ~FileSink() override {
    try {
      Close();
    } catch (...) {
    }
  }
  void Write(const std::string& line) override { out_ << line << '\n'; }
  void Close() override {
    if (!out_.is_open()) return;
    out_.close();
    if (!out_) throw RuntimeFailure(partial_ + ": write failed");
    std::filesystem::rename(partial_, path_);
  }

 private:
  std::string path_, partial_;
  std::ofstream out_;
};

class UdpSink : public EventSink {
 public:
  UdpSink(const std::string& host, int port, const std::string& spec) {
    address_.sin_family = AF_INET;
    address_.sin_port = htons(static_cast<uint16_t>(port));
    if (inet_pton(AF_INET, host.c_str(), &address_.sin_addr) != 1)
      throw InputError("--events " + spec + ": the host must be an IPv4 address, e.g. 127.0.0.1");
    socket_ = socket(AF_INET, SOCK_DGRAM, 0);
    if (socket_ < 0) throw RuntimeFailure("--events " + spec + ": " + std::strerror(errno));
  }
  ~UdpSink() override { close(socket_); }
  // A datagram nobody listens for is lost, as UDP is; the run goes on.
  void Write(const std::string& line) override {
    sendto(socket_, line.data(), line.size(), 0, reinterpret_cast<const sockaddr*>(&address_),
           sizeof address_);
  }

 private:
  int socket_ = -1;
  sockaddr_in address_{};
};

std::unique_ptr<EventSink> OpenUdp(const std::string& spec) {
  const std::string rest = spec.substr(6);
  const size_t colon = rest.rfind(':');
  int port = 0;
  if (colon != std::string::npos) {
    try {
      size_t used = 0;
      port = std::stoi(rest.substr(colon + 1), &used);
      if (used != rest.size() - colon - 1) port = 0;
    } catch (const std::exception&) {
      port = 0;
    }
  }
  if (colon == std::string::npos || port < 1 || port > 65535)
    throw InputError("--events " + spec + ": expected udp://HOST:PORT with a port 1-65535");
  return std::make_unique<UdpSink>(rest.substr(0, colon), port, spec);
}

// One event line built in a buffer that keeps its capacity, so writing a frame's events
// allocates nothing once the longest line has been seen (per-frame paths reuse buffers).
// Numbers print as nlohmann::json prints them (shortest round trip, ".0" on whole
// numbers, null when not finite), rounded as the other JSON outputs round.
class EventLine {
 public:
  EventLine& Begin(const char* event, double t, int64_t frame) {
    line_.clear();
    line_ += "{\"event\":\"";
    line_ += event;
    line_ += '"';
    return Key("t").Number(RoundTo(t, 0.0001)).Key("frame").Int(frame);
  }
  EventLine& Key(const char* key) {
    line_ += ",\"";
    line_ += key;
    line_ += "\":";
    return *this;
  }
  EventLine& Number(double value) {
    if (!std::isfinite(value)) {
      line_ += "null";
      return *this;
    }
    char text[32];
    const auto fixed =
        std::abs(value) < 1e15 ? std::chars_format::fixed : std::chars_format::general;
    const std::string_view number(text,
                                  std::to_chars(text, text + sizeof text, value, fixed).ptr - text);
    line_ += number;
    if (number.find_first_of(".e") == std::string_view::npos) line_ += ".0";
    return *this;
  }
  EventLine& Int(int64_t value) {
    char text[24];
    line_.append(text,
                 static_cast<size_t>(std::to_chars(text, text + sizeof text, value).ptr - text));
    return *this;
  }
  EventLine& Bool(bool value) {
    line_ += value ? "true" : "false";
    return *this;
  }
  EventLine& String(std::string_view value) {
    line_ += '"';
    for (const char c : value) {
      if (c == '"' || c == '\\') {
        line_ += '\\';
        line_ += c;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char escaped[8];
        std::snprintf(escaped, sizeof escaped, "\\u%04x", c);
        line_ += escaped;
      } else {
        line_ += c;
      }
    }
    line_ += '"';
    return *this;
  }
  // [x, y] (rounded to `step`).
  EventLine& Pair(double x, double y, double step = 0.01) {
    line_ += '[';
    Number(RoundTo(x, step));
    line_ += ',';
    Number(RoundTo(y, step));
    line_ += ']';
    return *this;
  }
  EventLine& Vec3(const cv::Vec3d& v, double step) {
    line_ += '[';
    for (int i = 0; i < 3; ++i) {
      if (i) line_ += ',';
      Number(RoundTo(v[i], step));
    }
    line_ += ']';
    return *this;
  }
  EventLine& Null() {
    line_ += "null";
    return *this;
  }
  EventLine& Raw(const char* text) {
    line_ += text;
    return *this;
  }
  const std::string& End() {
    line_ += '}';
    return line_;
  }

 private:
  std::string line_;
};

// The pose line of `handar pose` (PoseJson, same fields in the same order) after
// "event":"pose".
const std::string& PoseLine(const HandPose& pose, const Hand* hand, const Frame& frame,
                            EventLine* line) {
  line->Begin("pose", frame.t, frame.index);
  line->Key("tracked").Bool(pose.tracked()).Key("state").String(PoseStateName(pose.state));
  line->Key("confidence").Number(RoundTo(pose.confidence, 0.001));
  if (pose.drawn())
    line->Key("rvec").Vec3(pose.rvec, 1e-5).Key("tvec").Vec3(pose.tvec, 0.01);
  else
    line->Key("rvec").Null().Key("tvec").Null();
  line->Key("reproj_px");
  if (pose.tracked())
    line->Number(RoundTo(pose.reproj_px, 0.001));
  else
    line->Null();
  line->Key("fingertips").Raw("[");
  if (hand)
    for (size_t i = 0; i < hand->fingertips.size(); ++i) {
      if (i) line->Raw(",");
      line->Pair(hand->fingertips[i].position.x, hand->fingertips[i].position.y);
    }
  line->Raw("]").Key("palm_faces_camera");
  if (pose.drawn())
    line->Bool(pose.palm_faces_camera);
  else
    line->Null();
  line->Key("inliers").Int(pose.inliers).Key("status").String(PoseStatusName(pose.status));
  return line->End();
}

}  // namespace

const std::string& PoseEventLine(const HandPose& pose, const Hand* hand, const Frame& frame) {
  thread_local EventLine line;
  return PoseLine(pose, hand, frame, &line);
}

std::unique_ptr<EventSink> OpenEventSink(const std::string& spec) {
  if (spec == "-") return std::make_unique<StdoutSink>();
  if (spec.rfind("udp://", 0) == 0) return OpenUdp(spec);
  return std::make_unique<FileSink>(spec);
}

void EventFanout::Write(const std::string& line) {
  for (auto& sink : sinks_) sink->Write(line);
}

void EventFanout::Close() {
  for (auto& sink : sinks_) sink->Close();
}

void WriteFrameEvents(const ArPipeline& pipeline, const Frame& frame, EventSink* sink,
                      EventCounts* counts) {
  thread_local EventLine line;
  const HandPose& pose = pipeline.pose();
  if (pose.found) sink->Write(line.Begin("found", frame.t, frame.index).End());
  if (pose.lost) sink->Write(line.Begin("lost", frame.t, frame.index).End());
  if (pose.drawn()) sink->Write(PoseLine(pose, pipeline.marker_hand(), frame, &line));
  const GestureDebouncer::Change& change = pipeline.gesture_change();
  if (change.ended)
    sink->Write(
        line.Begin("gesture_end", frame.t, frame.index).Key("gesture").String(*change.ended).End());
  if (change.started)
    sink->Write(line.Begin("gesture_start", frame.t, frame.index)
                    .Key("gesture")
                    .String(*change.started)
                    .Key("score")
                    .Number(RoundTo(pipeline.gesture_scores().score, 0.0001))
                    .End());
  for (const TouchEvent& touch : pipeline.touches())
    sink->Write(line.Begin("touch", touch.t, touch.frame)
                    .Key("x")
                    .Number(RoundTo(touch.px.x))
                    .Key("y")
                    .Number(RoundTo(touch.px.y))
                    .Key("radius_px")
                    .Number(RoundTo(touch.radius_px))
                    .Key("surface_mm")
                    .Pair(touch.surface_mm.x, touch.surface_mm.y)
                    .Key("video_frame")
                    .Int(frame.index)
                    .End());
  for (const WidgetPress& press : pipeline.presses()) {
    line.Begin("press", press.t, press.frame).Key("widget").String(press.widget);
    line.Key("surface_mm").Pair(press.surface_mm.x, press.surface_mm.y);
    if (press.value) line.Key("value").Number(RoundTo(*press.value, 0.001));
    sink->Write(line.Key("video_frame").Int(frame.index).End());
  }
  if (!counts) return;
  ++counts->frames;
  counts->tracked += pose.tracked();
  counts->held += pose.state == PoseState::kHeld;
  counts->touches += static_cast<int64_t>(pipeline.touches().size());
  counts->presses += static_cast<int64_t>(pipeline.presses().size());
  if (change.started) {
    ++counts->gestures;
    counts->gesture_names.push_back(*change.started);
  }
  for (const WidgetPress& press : pipeline.presses()) counts->press_widgets.push_back(press.widget);
}

}  // namespace handar
