// Counter-based randomness for the synthetic scenes: every draw is a hash of (seed,
// stream, index), so a frame's content does not depend on which frames came before it,
// and the numbers are the same on every platform (no std:: distributions).
#pragma once

#include <cmath>
#include <cstdint>

namespace handar::synth_random {

// SplitMix64's finaliser: a bijective mix of 64 bits.
inline uint64_t Mix(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

inline uint64_t Hash(uint64_t seed, uint64_t stream, uint64_t index) {
  return Mix(Mix(Mix(seed) ^ stream) ^ index);
}

// Uniform in [lo, hi) from a hash.
inline double Uniform(uint64_t hash, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(hash >> 11) * 0x1.0p-53;
}

// A smooth signal in [-1, 1] over time `t` (s): three sines with periods drawn in
// [period_min, period_max] and random phases, amplitudes 1, 1/2, 1/3.
inline double Wave(uint64_t seed, uint64_t channel, double t, double period_min,
                   double period_max) {
  double sum = 0, norm = 0;
  for (uint64_t k = 0; k < 3; ++k) {
    const uint64_t h = Hash(seed, 0x7761766500000000ull + channel, k);
    const double period = Uniform(h, period_min, period_max);
    const double phase = Uniform(Mix(h), 0, 2 * M_PI);
    const double amplitude = 1.0 / static_cast<double>(k + 1);
    sum += amplitude * std::sin(2 * M_PI * t / period + phase);
    norm += amplitude;
  }
  return sum / norm;
}

}  // namespace handar::synth_random
