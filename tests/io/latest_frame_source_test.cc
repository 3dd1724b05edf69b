// The single-slot mailbox between the capture thread and the processing loop: the newest
// frame wins, nothing queues up, buffers rotate without allocation, shutdown is clean.
#include "io/latest_frame_source.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <set>
#include <stdexcept>
#include <thread>

namespace handar {
namespace {

Frame Numbered(int64_t index) {
  Frame f;
  f.image = cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(static_cast<double>(index % 256)));
  f.index = index;
  f.t = index * 0.01;
  return f;
}

TEST(FrameMailbox, NewestFrameWinsAndOverwrittenOnesAreCounted) {
  FrameMailbox mailbox;
  for (int64_t i = 0; i < 3; ++i) {
    Frame f = Numbered(i);
    EXPECT_EQ(mailbox.Put(&f), i > 0);
  }
  Frame got;
  ASSERT_TRUE(mailbox.Take(&got));
  EXPECT_EQ(got.index, 2);
  EXPECT_EQ(mailbox.dropped(), 2);
  // Nothing new: after Close, Take returns false instead of the old frame again.
  mailbox.Close("camera gone");
  EXPECT_FALSE(mailbox.Take(&got));
  EXPECT_EQ(got.index, 2);
  EXPECT_EQ(mailbox.CloseReason(), "camera gone");
}

TEST(FrameMailbox, AFrameLeftAtCloseIsStillHandedOver) {
  FrameMailbox mailbox;
  Frame f = Numbered(7);
  mailbox.Put(&f);
  mailbox.Close("");
  Frame got;
  ASSERT_TRUE(mailbox.Take(&got));
  EXPECT_EQ(got.index, 7);
  EXPECT_FALSE(mailbox.Take(&got));
}

TEST(FrameMailbox, BuffersRotateWithoutAllocation) {
  FrameMailbox mailbox;
  Frame produced, consumed;
  std::set<const uint8_t*> buffers;
  for (int i = 0; i < 200; ++i) {
    produced.image.create(48, 64, CV_8UC3);  // reuses the buffer the swap handed back
    produced.image.setTo(cv::Scalar::all(i % 256));
    produced.index = i;
    buffers.insert(produced.image.data);
    mailbox.Put(&produced);
    if (i % 3 == 0) {  // a slower consumer
      ASSERT_TRUE(mailbox.Take(&consumed));
      EXPECT_EQ(consumed.index, i);
      EXPECT_EQ(consumed.image.at<cv::Vec3b>(0, 0)[0], i % 256);
    }
  }
  EXPECT_LE(buffers.size(), 3u);  // the producer's, the slot's, the consumer's
}

// A camera stand-in: `count` numbered frames, one every `period`, then a reason; or it
// blocks until stopped when count < 0.
class TestProducer : public FrameSource {
 public:
  TestProducer(int count, std::chrono::microseconds period, bool throw_at_end = false)
      : count_(count), period_(period), throw_at_end_(throw_at_end) {}
  bool Read(Frame& frame) override {
    if (count_ < 0) {
      while (!stop_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      return false;
    }
    if (next_ == count_) {
      if (throw_at_end_) throw std::runtime_error("sensor fault");
      return false;
    }
    std::this_thread::sleep_for(period_);
    frame.image.create(8, 8, CV_8UC3);
    frame.image.setTo(cv::Scalar::all(next_ % 256));
    frame.index = next_++;
    frame.t = frame.index / 30.0;
    return true;
  }
  std::string EndReason() const override { return count_ >= 0 ? "test camera finished" : ""; }
  std::string Name() const override { return "test camera"; }
  void RequestStop() override { stop_ = true; }

 private:
  int count_;
  std::chrono::microseconds period_;
  bool throw_at_end_;
  int64_t next_ = 0;
  std::atomic<bool> stop_{false};
};

TEST(LatestFrameSource, ASlowConsumerSkipsToTheNewestFrame) {
  LatestFrameSource source(std::make_unique<TestProducer>(200, std::chrono::microseconds(500)));
  EXPECT_EQ(source.Name(), "test camera");
  Frame frame;
  int64_t last = -1;
  int reads = 0;
  while (source.Read(frame)) {
    EXPECT_GT(frame.index, last);  // never an old frame, never the same one twice
    EXPECT_EQ(frame.image.at<cv::Vec3b>(7, 7)[0], frame.index % 256);
    last = frame.index;
    ++reads;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(last, 199);
  EXPECT_LT(reads, 200);
  EXPECT_EQ(reads + source.dropped_frames(), 200);
  EXPECT_EQ(source.EndReason(), "test camera finished");
}

TEST(LatestFrameSource, AFrameKeptByTheConsumerIsNotOverwritten) {
  LatestFrameSource source(std::make_unique<TestProducer>(50, std::chrono::microseconds(200)));
  Frame frame;
  ASSERT_TRUE(source.Read(frame));
  const cv::Mat kept = frame.image;  // shares the buffer
  const int64_t kept_index = frame.index;
  while (source.Read(frame)) {
  }
  EXPECT_EQ(kept.at<cv::Vec3b>(0, 0)[0], kept_index % 256);
}

TEST(LatestFrameSource, AnExceptionInTheCaptureThreadEndsTheSourceWithItsMessage) {
  LatestFrameSource source(std::make_unique<TestProducer>(3, std::chrono::microseconds(0), true));
  Frame frame;
  while (source.Read(frame)) {
  }
  EXPECT_EQ(source.EndReason(), "sensor fault");
}

TEST(LatestFrameSource, DestructionStopsABlockedProducer) {
  auto source = std::make_unique<LatestFrameSource>(
      std::make_unique<TestProducer>(-1, std::chrono::microseconds(0)));
  std::thread reader([&] {
    Frame frame;
    EXPECT_FALSE(source->Read(frame));  // woken by the stop, not left waiting
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  source->RequestStop();
  reader.join();
  source.reset();  // joins the capture thread
  SUCCEED();
}

}  // namespace
}  // namespace handar
