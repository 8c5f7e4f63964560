#include "throng/core/error.hpp"
#include "throng/render/image.hpp"

#include <gtest/gtest.h>

namespace throng::render {
namespace {

TEST(Png, RoundTripKeepsEveryPixel) {
  Image image(37, 23);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      image.set(x, y, {static_cast<std::uint8_t>(x * 7), static_cast<std::uint8_t>(y * 11),
                       static_cast<std::uint8_t>(x ^ y), static_cast<std::uint8_t>(255 - x)});
  const auto path = std::filesystem::temp_directory_path() / "throng_png_roundtrip.png";
  write_png(image, path);
  const Image back = read_png(path);
  ASSERT_EQ(back.width, image.width);
  ASSERT_EQ(back.height, image.height);
  EXPECT_EQ(back.pixels, image.pixels);
  std::filesystem::remove(path);
}

TEST(Png, UnwritablePathIsAnInputError) {
  const Image image(4, 4);
  EXPECT_THROW(write_png(image, "/nonexistent-dir/x.png"), InputError);
  EXPECT_THROW(read_png("/nonexistent-dir/x.png"), InputError);
}

TEST(Image, DownsampleAveragesBlocks) {
  Image image(4, 2, {0, 0, 0, 255});
  image.set(0, 0, {255, 255, 255, 255});
  image.set(1, 1, {255, 255, 255, 255});
  const Image small = image.downsample(2);
  ASSERT_EQ(small.width, 2);
  ASSERT_EQ(small.height, 1);
  EXPECT_EQ(small.at(0, 0)[0], 127);
  EXPECT_EQ(small.at(1, 0)[0], 0);
}

}  // namespace
}  // namespace throng::render
