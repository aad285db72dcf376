#include "gammarl/core/image.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace gammarl {

Image::Image(int w, int h, Rgb background)
    : width(w), height(h), pixels(static_cast<size_t>(w) * static_cast<size_t>(h) * 3) {
  fill_rect(0, 0, w - 1, h - 1, background);
}

void Image::set(int x, int y, Rgb color) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  const size_t i = (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 3;
  std::copy(color.begin(), color.end(), pixels.begin() + static_cast<std::ptrdiff_t>(i));
}

Rgb Image::at(int x, int y) const {
  const size_t i = (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 3;
  return {pixels[i], pixels[i + 1], pixels[i + 2]};
}

void Image::fill_rect(int x0, int y0, int x1, int y1, Rgb color) {
  for (int y = std::max(0, y0); y <= std::min(height - 1, y1); ++y)
    for (int x = std::max(0, x0); x <= std::min(width - 1, x1); ++x) set(x, y, color);
}

void Image::fill_disc(double cx, double cy, double r, Rgb color) {
  for (int y = static_cast<int>(std::floor(cy - r)); y <= static_cast<int>(std::ceil(cy + r)); ++y)
    for (int x = static_cast<int>(std::floor(cx - r)); x <= static_cast<int>(std::ceil(cx + r)); ++x)
      if ((x + 0.5 - cx) * (x + 0.5 - cx) + (y + 0.5 - cy) * (y + 0.5 - cy) <= r * r) set(x, y, color);
}

void Image::draw_line(double x0, double y0, double x1, double y1, double thickness, Rgb color) {
  const double r = std::max(0.5, thickness / 2);
  const double dx = x1 - x0, dy = y1 - y0, length2 = dx * dx + dy * dy;
  const int xa = static_cast<int>(std::floor(std::min(x0, x1) - r));
  const int xb = static_cast<int>(std::ceil(std::max(x0, x1) + r));
  const int ya = static_cast<int>(std::floor(std::min(y0, y1) - r));
  const int yb = static_cast<int>(std::ceil(std::max(y0, y1) + r));
  for (int y = ya; y <= yb; ++y)
    for (int x = xa; x <= xb; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      // Distance from the pixel's centre to the segment.
      const double t = length2 > 0 ? std::clamp(((px - x0) * dx + (py - y0) * dy) / length2, 0.0, 1.0) : 0.0;
      const double ex = px - (x0 + t * dx), ey = py - (y0 + t * dy);
      if (ex * ex + ey * ey <= r * r) set(x, y, color);
    }
}

std::string terminal_text(const Image& image) {
  std::string out;
  for (int y = 0; y < image.height; y += 2) {
    for (int x = 0; x < image.width; ++x) {
      const Rgb top = image.at(x, y);
      const Rgb bottom = y + 1 < image.height ? image.at(x, y + 1) : Rgb{0, 0, 0};
      out += fmt::format("\x1b[38;2;{};{};{}m\x1b[48;2;{};{};{}m\u2580", top[0], top[1], top[2],
                         bottom[0], bottom[1], bottom[2]);
    }
    out += "\x1b[0m\n";
  }
  return out;
}

}  // namespace gammarl
