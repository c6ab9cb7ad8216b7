#include "render/image.hpp"
#include "render_test_util.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace apfsim::render {
namespace {

using testing::temp_path;

TEST(Image, PngRoundTripKeepsSizeAndPixels) {
  Image img;
  img.resize(37, 21, Rgba{0.f, 0.f, 1.f, 1.f});
  img.set(0, 0, Pixel{255, 0, 0, 255});
  img.set(36, 20, Pixel{0, 255, 0, 255});
  img.set(10, 5, Pixel{12, 34, 56, 128});
  const std::string path = temp_path("roundtrip.png");
  ASSERT_TRUE(write_png(path, img).ok());
  Image back;
  const Status st = read_png(path, &back);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 21);
  EXPECT_EQ(back.rgba, img.rgba);
  EXPECT_EQ(back.at(0, 0).r, 255);
  EXPECT_EQ(back.at(36, 20).g, 255);
  EXPECT_EQ(back.at(10, 5).a, 128);
  std::remove(path.c_str());
}

TEST(Image, ReadMissingFileReportsPath) {
  Image img;
  const Status st = read_png("/nonexistent/dir/nothing.png", &img);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message.find("/nonexistent/dir/nothing.png"), std::string::npos);
}

TEST(Image, ReadNonPngFails) {
  const std::string path = temp_path("not_a.png");
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fputs("definitely not a png", f);
  std::fclose(f);
  Image img;
  EXPECT_FALSE(read_png(path, &img).ok());
  std::remove(path.c_str());
}

TEST(Image, WriteEmptyOrInconsistentFails) {
  Image img;
  EXPECT_FALSE(write_png(temp_path("empty.png"), img).ok());
  img.width = 4;
  img.height = 4;
  img.rgba.resize(10);
  EXPECT_FALSE(write_png(temp_path("bad.png"), img).ok());
  Image ok;
  ok.resize(2, 2);
  EXPECT_FALSE(write_png("/nonexistent/dir/x.png", ok).ok());
}

TEST(Image, AtOutOfRangeIsZeroAndSetIgnored) {
  Image img;
  img.resize(3, 3, Rgba{1.f, 1.f, 1.f, 1.f});
  img.set(-1, 0, Pixel{1, 2, 3, 4});
  img.set(3, 3, Pixel{1, 2, 3, 4});
  EXPECT_EQ(img.at(-1, 0).a, 0);
  EXPECT_EQ(img.at(0, 3).a, 0);
  EXPECT_EQ(img.at(2, 2).r, 255);
}

TEST(Image, FlipVertical) {
  Image img;
  img.resize(2, 3);
  img.set(0, 0, Pixel{9, 0, 0, 255});
  img.set(1, 2, Pixel{0, 7, 0, 255});
  flip_vertical(&img);
  EXPECT_EQ(img.at(0, 2).r, 9);
  EXPECT_EQ(img.at(1, 0).g, 7);
  EXPECT_EQ(img.at(0, 0).r, 0);
}

TEST(Image, DownsampleAveragesBlocks) {
  Image img;
  img.resize(4, 2, Rgba{0.f, 0.f, 0.f, 1.f});
  img.set(0, 0, Pixel{255, 0, 0, 255});
  img.set(1, 1, Pixel{255, 0, 0, 255});
  img.set(2, 0, Pixel{100, 100, 100, 255});
  img.set(3, 0, Pixel{100, 100, 100, 255});
  img.set(2, 1, Pixel{100, 100, 100, 255});
  img.set(3, 1, Pixel{100, 100, 100, 255});
  Image out;
  ASSERT_TRUE(downsample(img, 2, &out).ok());
  ASSERT_EQ(out.width, 2);
  ASSERT_EQ(out.height, 1);
  EXPECT_EQ(out.at(0, 0).r, 128);  // (255 + 255) / 4 rounded
  EXPECT_EQ(out.at(0, 0).g, 0);
  EXPECT_EQ(out.at(1, 0).r, 100);
  EXPECT_FALSE(downsample(img, 3, &out).ok());
  EXPECT_FALSE(downsample(img, 0, &out).ok());
}

TEST(Image, ColorConversionClampsAndHandlesNaN) {
  EXPECT_EQ(to_u8(-1.f), 0);
  EXPECT_EQ(to_u8(2.f), 255);
  EXPECT_EQ(to_u8(std::nanf("")), 0);
  EXPECT_EQ(to_u8(0.5f), 128);
}

}  // namespace
}  // namespace apfsim::render
