// Events for other programs (docs/architecture.md, "JSON lines"): one JSON object per line with "event"
// and "t": pose, gesture_start / gesture_end, touch, press, lost / found. A sink sends
// them to stdout, a file (written under a temporary name, renamed when closed, so a file
// with its final name is whole) or a UDP port on this machine, one datagram per line.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "app/ar_pipeline.h"

namespace handar {

class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual void Write(const std::string& line) = 0;  // without the newline
  // Finishes the output (a file gets its final name); the destructor does it too.
  virtual void Close() {}
};

// "-" stdout, "udp://HOST:PORT" (an IPv4 address, e.g. 127.0.0.1), anything else a file
// path. InputError for a malformed udp:// spec; RuntimeFailure when it cannot be opened.
std::unique_ptr<EventSink> OpenEventSink(const std::string& spec);

// Several sinks as one.
class EventFanout : public EventSink {
 public:
  void Add(std::unique_ptr<EventSink> sink) { sinks_.push_back(std::move(sink)); }
  void Write(const std::string& line) override;
  void Close() override;

 private:
  std::vector<std::unique_ptr<EventSink>> sinks_;
};

// Counts of what a run produced, for summaries.
struct EventCounts {
  int64_t frames = 0, tracked = 0, held = 0, touches = 0, presses = 0, gestures = 0;
  std::vector<std::string> gesture_names;  // every gesture_start, in order
  std::vector<std::string> press_widgets;  // every press, in order
};

// The events of the pipeline's last frame, in order: found/lost, pose (when a pose is
// drawn: tracked or held), gesture_end, gesture_start, touch, press. Updates `counts`
// when given.
// The "pose" event of a frame: the fields of PoseJson (src/app/pose_pipeline.h), the line of
// `handar pose`, after "event":"pose". Valid until the next call on this thread.
const std::string& PoseEventLine(const HandPose& pose, const Hand* hand, const Frame& frame);

void WriteFrameEvents(const ArPipeline& pipeline, const Frame& frame, EventSink* sink,
                      EventCounts* counts = nullptr);

}  // namespace handar
