// RGBA8 images in memory and their PNG encoding (libpng). Used by every
// renderer in this layer and by the tests to decode what was written.
#pragma once

#include "core/types.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace apfsim::render {

// Straight (non-premultiplied) colour, components in [0, 1].
struct Rgba {
  float r = 0.f, g = 0.f, b = 0.f, a = 1.f;
};

struct Pixel {
  std::uint8_t r = 0, g = 0, b = 0, a = 0;
};

// Row-major RGBA8, top row first (image convention, not GL convention):
// pixel (x, y) is column x from the left, row y from the top.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes

  bool empty() const { return width <= 0 || height <= 0; }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  // Out-of-range coordinates return a zero pixel.
  Pixel at(int x, int y) const;
  void set(int x, int y, Pixel p);
  void resize(int w, int h, Rgba fill = Rgba{0.f, 0.f, 0.f, 0.f});
};

std::uint8_t to_u8(float c);  // clamps to [0, 1], rounds
Pixel to_pixel(const Rgba& c);

// Encodes `img` as an 8-bit RGBA PNG. Fails on an empty image or an
// unwritable path.
Status write_png(const std::string& path, const Image& img);
// Decodes any PNG libpng reads into RGBA8 (palette, grey, 16-bit converted).
Status read_png(const std::string& path, Image* out);

// Flips rows in place (GL bottom-up <-> image top-down).
void flip_vertical(Image* img);
// Averages factor x factor blocks (supersampling resolve). `in` dimensions
// must be multiples of `factor`.
Status downsample(const Image& in, int factor, Image* out);

}  // namespace apfsim::render
