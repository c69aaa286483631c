#pragma once
// Reads a PNG with cairo so that the picture tests can look at pixels.
#include <cairo.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace mloco::apps::testing {

struct Pixel {
  int r = 0, g = 0, b = 0;
  bool nearWhite(int tolerance = 12) const {
    return r > 255 - tolerance && g > 255 - tolerance && b > 255 - tolerance;
  }
  int sum() const { return r + g + b; }
};

class PngPixels {
 public:
  explicit PngPixels(const std::string& path) {
    cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
    ok_ = cairo_surface_status(s) == CAIRO_STATUS_SUCCESS;
    if (ok_) {
      cairo_surface_flush(s);
      width_ = cairo_image_surface_get_width(s);
      height_ = cairo_image_surface_get_height(s);
      const int stride = cairo_image_surface_get_stride(s);
      const unsigned char* data = cairo_image_surface_get_data(s);
      pixels_.resize(std::size_t(width_) * height_);
      for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) {
          std::uint32_t v;
          std::memcpy(&v, data + y * stride + 4 * x, 4);
          pixels_[std::size_t(y) * width_ + x] = {int((v >> 16) & 255), int((v >> 8) & 255), int(v & 255)};
        }
    }
    cairo_surface_destroy(s);
  }
  bool ok() const { return ok_; }
  int width() const { return width_; }
  int height() const { return height_; }
  Pixel at(int x, int y) const { return pixels_.at(std::size_t(y) * width_ + x); }
  /// Pixels in the square of half-width `r` around (x, y) that are not near white.
  int inkAround(int x, int y, int r) const {
    int n = 0;
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (x + dx >= 0 && x + dx < width_ && y + dy >= 0 && y + dy < height_ &&
            !at(x + dx, y + dy).nearWhite())
          ++n;
    return n;
  }

 private:
  bool ok_ = false;
  int width_ = 0, height_ = 0;
  std::vector<Pixel> pixels_;
};

}  // namespace mloco::apps::testing
