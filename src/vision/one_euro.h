// The One Euro filter (Casiez et al., CHI 2012): a low-pass filter whose cut-off rises
// with speed, so a still fingertip stops jittering while a moving one keeps up.
#pragma once

#include <cmath>

namespace handar {

struct OneEuroParams {
  double min_cutoff_hz = 1.5;  // cut-off at rest
  double beta = 0.01;          // cut-off growth per unit/s of speed
  double derivative_cutoff_hz = 1.0;
};

class OneEuroFilter {
 public:
  OneEuroFilter() = default;
  explicit OneEuroFilter(const OneEuroParams& params) : params_(params) {}

  void Reset() { initialised_ = false; }

  // t in seconds, strictly increasing; a repeated or earlier t returns the last value.
  double Filter(double value, double t) {
    if (!initialised_) {
      initialised_ = true;
      value_ = value;
      derivative_ = 0;
      t_ = t;
      return value_;
    }
    const double dt = t - t_;
    if (!(dt > 0)) return value_;
    t_ = t;
    derivative_ =
        Blend(derivative_, (value - value_) / dt, Alpha(params_.derivative_cutoff_hz, dt));
    const double cutoff = params_.min_cutoff_hz + params_.beta * std::abs(derivative_);
    value_ = Blend(value_, value, Alpha(cutoff, dt));
    return value_;
  }

 private:
  static double Alpha(double cutoff_hz, double dt) {
    const double tau = 1.0 / (2 * M_PI * cutoff_hz);
    return 1.0 / (1.0 + tau / dt);
  }
  static double Blend(double previous, double value, double alpha) {
    return previous + alpha * (value - previous);
  }

  OneEuroParams params_;
  bool initialised_ = false;
  double value_ = 0, derivative_ = 0, t_ = 0;
};

}  // namespace handar
