#pragma once

#include "throng/render/image.hpp"

namespace throng::render {

// A perceptually ordered colour for t in [0, 1] (dark blue -> green -> yellow),
// close to matplotlib's viridis; t outside [0, 1] is clamped.
Rgba viridis(double t);

// c scaled by `factor` (>= 0), alpha kept.
Rgba shade(Rgba c, double factor);

}  // namespace throng::render
