#include "io/latest_frame_source.h"

#include <exception>
#include <utility>

namespace handar {

bool FrameMailbox::Put(Frame* frame) {
  bool dropped;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::swap(slot_, *frame);
    dropped = fresh_;
    if (dropped) ++dropped_;
    fresh_ = true;
  }
  changed_.notify_one();
  return dropped;
}

bool FrameMailbox::Take(Frame* frame) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return fresh_ || closed_; });
  if (!fresh_) return false;
  std::swap(slot_, *frame);
  fresh_ = false;
  return true;
}

void FrameMailbox::Close(const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return;
    closed_ = true;
    reason_ = reason;
  }
  changed_.notify_all();
}

std::string FrameMailbox::CloseReason() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reason_;
}

int64_t FrameMailbox::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

LatestFrameSource::LatestFrameSource(std::unique_ptr<FrameSource> producer)
    : producer_(std::move(producer)),
      name_(producer_->Name()),
      description_(producer_->Describe()),
      thread_([this] { Capture(); }) {}

LatestFrameSource::~LatestFrameSource() {
  RequestStop();
  thread_.join();
}

void LatestFrameSource::RequestStop() {
  producer_->RequestStop();
  mailbox_.Close("");
}

void LatestFrameSource::Capture() {
  Frame frame;
  try {
    while (true) {
      // A buffer the consumer still shares (it kept a copy of the image header) must not
      // be written over: let the converter allocate a fresh one.
      if (frame.image.u != nullptr && frame.image.u->refcount > 1) frame.image.release();
      if (!producer_->Read(frame)) break;
      mailbox_.Put(&frame);
    }
    mailbox_.Close(producer_->EndReason());
  } catch (const std::exception& e) {
    mailbox_.Close(e.what());
  }
}

bool LatestFrameSource::Read(Frame& frame) { return mailbox_.Take(&frame); }

}  // namespace handar
