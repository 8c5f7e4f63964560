#pragma once
// Vector types. Geometry is in metres, double precision unless a type says
// otherwise; Z is up.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace throng {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec2f = Eigen::Vector2f;
using Vec3f = Eigen::Vector3f;

// z component of the 3D cross product: > 0 when b is counter-clockwise of a.
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// a rotated by +90 degrees.
inline Vec2 perp(const Vec2& a) { return {-a.y(), a.x()}; }

}  // namespace throng
