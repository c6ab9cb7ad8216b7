#include "render/image.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace apfsim::render {

Pixel Image::at(int x, int y) const {
  if (!contains(x, y)) return Pixel{};
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                         static_cast<std::size_t>(x)) * 4u;
  return Pixel{rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
}

void Image::set(int x, int y, Pixel p) {
  if (!contains(x, y)) return;
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                         static_cast<std::size_t>(x)) * 4u;
  rgba[i] = p.r;
  rgba[i + 1] = p.g;
  rgba[i + 2] = p.b;
  rgba[i + 3] = p.a;
}

void Image::resize(int w, int h, Rgba fill) {
  width = std::max(0, w);
  height = std::max(0, h);
  const Pixel p = to_pixel(fill);
  rgba.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4u);
  for (std::size_t i = 0; i < rgba.size(); i += 4) {
    rgba[i] = p.r;
    rgba[i + 1] = p.g;
    rgba[i + 2] = p.b;
    rgba[i + 3] = p.a;
  }
}

std::uint8_t to_u8(float c) {
  if (!(c > 0.f)) return 0;  // also maps NaN to 0
  if (c >= 1.f) return 255;
  return static_cast<std::uint8_t>(std::lround(c * 255.f));
}

Pixel to_pixel(const Rgba& c) { return Pixel{to_u8(c.r), to_u8(c.g), to_u8(c.b), to_u8(c.a)}; }

Status write_png(const std::string& path, const Image& img) {
  if (img.empty()) return Status::Error(Status::Code::kInvalidInput, "write_png: empty image for " + path);
  if (img.rgba.size() != static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 4u) {
    return Status::Error(Status::Code::kInvalidInput, "write_png: pixel buffer size does not match " +
                                                          std::to_string(img.width) + "x" +
                                                          std::to_string(img.height));
  }
  png_image pi;
  std::memset(&pi, 0, sizeof(pi));
  pi.version = PNG_IMAGE_VERSION;
  pi.width = static_cast<png_uint_32>(img.width);
  pi.height = static_cast<png_uint_32>(img.height);
  pi.format = PNG_FORMAT_RGBA;
  const int ok = png_image_write_to_file(&pi, path.c_str(), 0, img.rgba.data(), img.width * 4, nullptr);
  if (!ok) {
    std::string msg = "write_png: cannot write " + path + ": " + pi.message;
    png_image_free(&pi);
    return Status::Error(Status::Code::kInternal, msg);
  }
  png_image_free(&pi);
  return Status::Ok();
}

Status read_png(const std::string& path, Image* out) {
  if (!out) return Status::Error(Status::Code::kInvalidInput, "read_png: null output");
  png_image pi;
  std::memset(&pi, 0, sizeof(pi));
  pi.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&pi, path.c_str())) {
    std::string msg = "read_png: cannot open " + path + ": " + pi.message;
    png_image_free(&pi);
    return Status::Error(Status::Code::kInvalidInput, msg);
  }
  pi.format = PNG_FORMAT_RGBA;
  Image img;
  img.width = static_cast<int>(pi.width);
  img.height = static_cast<int>(pi.height);
  try {
    img.rgba.assign(PNG_IMAGE_SIZE(pi), 0);
  } catch (const std::exception&) {
    png_image_free(&pi);
    return Status::Error(Status::Code::kInternal, "read_png: out of memory for " + path);
  }
  if (!png_image_finish_read(&pi, nullptr, img.rgba.data(), 0, nullptr)) {
    std::string msg = "read_png: cannot decode " + path + ": " + pi.message;
    png_image_free(&pi);
    return Status::Error(Status::Code::kInvalidInput, msg);
  }
  png_image_free(&pi);
  *out = std::move(img);
  return Status::Ok();
}

void flip_vertical(Image* img) {
  if (!img || img->empty()) return;
  const std::size_t row = static_cast<std::size_t>(img->width) * 4u;
  std::vector<std::uint8_t> tmp(row);
  for (int y = 0; y < img->height / 2; ++y) {
    std::uint8_t* a = img->rgba.data() + static_cast<std::size_t>(y) * row;
    std::uint8_t* b = img->rgba.data() + static_cast<std::size_t>(img->height - 1 - y) * row;
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
}

Status downsample(const Image& in, int factor, Image* out) {
  if (!out) return Status::Error(Status::Code::kInvalidInput, "downsample: null output");
  if (factor < 1) return Status::Error(Status::Code::kInvalidInput, "downsample: factor must be >= 1");
  if (in.empty() || in.width % factor != 0 || in.height % factor != 0) {
    return Status::Error(Status::Code::kInvalidInput, "downsample: image size is not a multiple of the factor");
  }
  if (factor == 1) {
    *out = in;
    return Status::Ok();
  }
  Image res;
  res.width = in.width / factor;
  res.height = in.height / factor;
  res.rgba.assign(static_cast<std::size_t>(res.width) * static_cast<std::size_t>(res.height) * 4u, 0);
  const unsigned n = static_cast<unsigned>(factor * factor);
  const std::size_t in_row = static_cast<std::size_t>(in.width) * 4u;
  for (int y = 0; y < res.height; ++y) {
    for (int x = 0; x < res.width; ++x) {
      unsigned acc[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < factor; ++dy) {
        const std::uint8_t* p = in.rgba.data() + static_cast<std::size_t>(y * factor + dy) * in_row +
                                static_cast<std::size_t>(x * factor) * 4u;
        for (int dx = 0; dx < factor; ++dx, p += 4) {
          acc[0] += p[0];
          acc[1] += p[1];
          acc[2] += p[2];
          acc[3] += p[3];
        }
      }
      std::uint8_t* q = res.rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(res.width) +
                                           static_cast<std::size_t>(x)) * 4u;
      for (int c = 0; c < 4; ++c) q[c] = static_cast<std::uint8_t>((acc[c] + n / 2) / n);
    }
  }
  *out = std::move(res);
  return Status::Ok();
}

}  // namespace apfsim::render
