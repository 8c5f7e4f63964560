#pragma once
// Deterministic random numbers. Every consumer (an agent, a spawner) draws
// from its own stream, derived from the scene seed and a stable stream id, so
// results never depend on the thread count or on evaluation order. The
// distributions are implemented here, not taken from <random>, whose output
// differs between standard libraries.

#include <cstdint>

namespace throng {

class Rng {
 public:
  // Stream `stream` of seed `seed`: different streams are independent.
  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0);

  std::uint64_t next_u64();
  double uniform();                      // [0, 1)
  double uniform(double lo, double hi);  // [lo, hi)
  // Uniform integer in [0, n), without modulo bias; n > 0.
  std::uint64_t below(std::uint64_t n);
  double normal();                       // mean 0, sd 1
  double normal(double mean, double sd);
  // Normal, redrawn until inside [lo, hi] (falls back to clamping after 64 draws).
  double clipped_normal(double mean, double sd, double lo, double hi);

 private:
  std::uint64_t s_[4];
};

}  // namespace throng
