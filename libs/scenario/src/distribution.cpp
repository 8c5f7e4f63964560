#include "throng/scenario/distribution.hpp"

#include <algorithm>

namespace throng::scenario {

double Distribution::lowest() const { return kind == DistributionKind::constant ? mean : min; }

double Distribution::highest() const { return kind == DistributionKind::constant ? mean : max; }

double sample(const Distribution& d, Rng& rng) {
  switch (d.kind) {
    case DistributionKind::constant:
      return d.mean;
    case DistributionKind::uniform:
      return d.min == d.max ? d.min : rng.uniform(d.min, d.max);
    case DistributionKind::normal:
      if (d.sd == 0) return std::clamp(d.mean, d.min, d.max);
      return rng.clipped_normal(d.mean, d.sd, d.min, d.max);
  }
  return d.mean;
}

}  // namespace throng::scenario
