// Live sources are read by a capture thread that always hands the newest frame to the
// processing loop: a single-slot mailbox, so a slow consumer skips frames instead of
// falling behind a growing queue. Frames rotate through three buffers (the producer's,
// the slot, the consumer's), so the steady state allocates nothing.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "io/frame_source.h"

namespace handar {

class FrameMailbox {
 public:
  // Producer: swaps `frame` into the slot; `frame` gets back the slot's old buffer for
  // reuse. Returns true when that old frame had not been taken (it is dropped).
  bool Put(Frame* frame);
  // Consumer: waits for a frame newer than the last one taken, or for Close(). Swaps it
  // into `frame` (whose old buffer goes back to the producer). False when closed and no
  // new frame is left.
  bool Take(Frame* frame);
  // No more frames; wakes a waiting Take. `reason` as FrameSource::EndReason.
  void Close(const std::string& reason);
  std::string CloseReason() const;
  int64_t dropped() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  Frame slot_;
  bool fresh_ = false;
  bool closed_ = false;
  std::string reason_;
  int64_t dropped_ = 0;
};

// Runs `producer` (a camera source whose Read blocks until the next frame) on its own
// thread; Read returns the newest frame. The destructor stops the producer and joins.
class LatestFrameSource : public FrameSource {
 public:
  explicit LatestFrameSource(std::unique_ptr<FrameSource> producer);
  ~LatestFrameSource() override;
  LatestFrameSource(const LatestFrameSource&) = delete;
  LatestFrameSource& operator=(const LatestFrameSource&) = delete;

  // Blocks until a frame newer than the last one read is there; false once the producer
  // has ended (EndReason() then is its reason, or its exception's message).
  bool Read(Frame& frame) override;
  std::string EndReason() const override { return mailbox_.CloseReason(); }
  std::string Name() const override { return name_; }
  std::string Describe() const override { return description_; }
  void RequestStop() override;
  // Frames the producer captured that were replaced before being read.
  int64_t dropped_frames() const { return mailbox_.dropped(); }

 private:
  void Capture();

  std::unique_ptr<FrameSource> producer_;
  std::string name_, description_;
  FrameMailbox mailbox_;
  std::thread thread_;
};

}  // namespace handar
