#pragma once
// A per-agent quantity drawn when the agent is spawned (radius, speeds):
// a constant, a normal clipped to [min, max], or a uniform on [min, max].
//
//   preferred_speed = 1.34                                         # constant
//   preferred_speed = { kind = "normal", mean = 1.34, sd = 0.26, min = 0.5, max = 2.2 }
//   preferred_speed = { kind = "uniform", min = 1.0, max = 1.6 }

#include "throng/core/rng.hpp"

#include <limits>

namespace throng::scenario {

enum class DistributionKind { constant, normal, uniform };

struct Distribution {
  DistributionKind kind = DistributionKind::constant;
  double mean = 0;  // constant: the value; normal: the mean
  double sd = 0;    // normal only [Limit: >= 0]
  // uniform: the range (both required); normal: the clip bounds, ±∞ when not
  // given. [Limit: min <= max]
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();

  // The smallest and largest values a draw can give.
  double lowest() const;
  double highest() const;
  friend bool operator==(const Distribution&, const Distribution&) = default;
};

inline Distribution constant(double value) { return {DistributionKind::constant, value}; }

// One draw. A normal is redrawn until inside [min, max] (a truncated
// normal: no pile-up at the bounds), as Rng::clipped_normal does.
double sample(const Distribution& distribution, Rng& rng);

}  // namespace throng::scenario
