#include "throng/core/error.hpp"
#include "throng/core/geometry.hpp"

#include <gtest/gtest.h>

namespace throng {
namespace {

TEST(Polygon2, SignedAreaFollowsOrientation) {
  Polygon2 square{{{0, 0}, {2, 0}, {2, 3}, {0, 3}}};
  EXPECT_DOUBLE_EQ(square.signed_area(), 6.0);
  std::reverse(square.vertices.begin(), square.vertices.end());
  EXPECT_DOUBLE_EQ(square.signed_area(), -6.0);
  EXPECT_DOUBLE_EQ(square.area(), 6.0);
}

TEST(Polygon2, BoundsAndEdges) {
  const Polygon2 tri{{{1, 1}, {4, 2}, {2, 5}}};
  const Aabb2 box = tri.bounds();
  EXPECT_EQ(box.min, Vec2(1, 1));
  EXPECT_EQ(box.max, Vec2(4, 5));
  EXPECT_EQ(tri.edge(2).a, Vec2(2, 5));
  EXPECT_EQ(tri.edge(2).b, Vec2(1, 1));
}

TEST(Aabb, EmptyUntilAPointIsAdded) {
  Aabb3 box;
  EXPECT_TRUE(box.empty());
  EXPECT_EQ(box.size(), Vec3::Zero());
  box.add(Vec3(1, 2, 3));
  EXPECT_FALSE(box.empty());
  box.add(Vec3(-1, 0, 5));
  EXPECT_EQ(box.size(), Vec3(2, 2, 2));
  EXPECT_TRUE(box.contains(Vec3(0, 1, 4)));
  EXPECT_FALSE(box.contains(Vec3(0, 3, 4)));
}

TEST(Aabb, Overlap) {
  Aabb2 a, b, c;
  a.add(Vec2(0, 0)), a.add(Vec2(1, 1));
  b.add(Vec2(1, 1)), b.add(Vec2(2, 2));  // touching corners overlap
  c.add(Vec2(1.5, 0)), c.add(Vec2(2, 0.5));
  EXPECT_TRUE(a.overlaps(b));
  EXPECT_FALSE(a.overlaps(c));
}

TEST(InputError, MessageNamesFileAndLine) {
  const InputError with_line("scene.toml", "unknown key 'foo'", 12);
  EXPECT_STREQ(with_line.what(), "scene.toml:12: unknown key 'foo'");
  EXPECT_EQ(with_line.line(), 12);
  const InputError binary("a.navmesh", "bad checksum");
  EXPECT_STREQ(binary.what(), "a.navmesh: bad checksum");
  EXPECT_EQ(binary.message(), "bad checksum");
}

}  // namespace
}  // namespace throng
