#include "app/events.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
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

nlohmann::ordered_json Event(const char* type, double t, int64_t frame) {
  return {{"event", type}, {"t", RoundTo(t, 0.0001)}, {"frame", frame}};
}

}  // namespace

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
  const HandPose& pose = pipeline.pose();
  if (pose.found) sink->Write(Event("found", frame.t, frame.index).dump());
  if (pose.lost) sink->Write(Event("lost", frame.t, frame.index).dump());
  if (pose.tracked) {
    nlohmann::ordered_json line = {{"event", "pose"}};
    line.update(PoseJson(frame.index, frame.t, pose, pipeline.marker_hand()));
    sink->Write(line.dump());
  }
  const GestureDebouncer::Change& change = pipeline.gesture_change();
  if (change.ended) {
    auto line = Event("gesture_end", frame.t, frame.index);
    line["gesture"] = *change.ended;
    sink->Write(line.dump());
  }
  if (change.started) {
    auto line = Event("gesture_start", frame.t, frame.index);
    line["gesture"] = *change.started;
    line["score"] = RoundTo(pipeline.gesture_scores().score, 0.0001);
    sink->Write(line.dump());
  }
  for (const TouchEvent& touch : pipeline.touches()) {
    auto line = Event("touch", touch.t, touch.frame);
    line["x"] = RoundTo(touch.px.x);
    line["y"] = RoundTo(touch.px.y);
    line["radius_px"] = RoundTo(touch.radius_px);
    line["surface_mm"] = {RoundTo(touch.surface_mm.x), RoundTo(touch.surface_mm.y)};
    line["video_frame"] = frame.index;
    sink->Write(line.dump());
  }
  for (const WidgetPress& press : pipeline.presses()) {
    auto line = Event("press", press.t, press.frame);
    line["widget"] = press.widget;
    line["surface_mm"] = {RoundTo(press.surface_mm.x), RoundTo(press.surface_mm.y)};
    if (press.value) line["value"] = RoundTo(*press.value, 0.001);
    line["video_frame"] = frame.index;
    sink->Write(line.dump());
  }
  if (!counts) return;
  ++counts->frames;
  counts->tracked += pose.tracked;
  counts->touches += static_cast<int64_t>(pipeline.touches().size());
  counts->presses += static_cast<int64_t>(pipeline.presses().size());
  if (change.started) {
    ++counts->gestures;
    counts->gesture_names.push_back(*change.started);
  }
  for (const WidgetPress& press : pipeline.presses()) counts->press_widgets.push_back(press.widget);
}

}  // namespace handar
