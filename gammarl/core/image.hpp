#pragma once
// RGB images of environments (Gymnasium's "rgb_array" render mode, `gammarl play --render`):
// an 8-bit RGB raster with the few drawing primitives the renderers need, and its display in
// a terminal (two pixel rows per text row, 24-bit colour half blocks).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gammarl {

using Rgb = std::array<uint8_t, 3>;

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // height x width x 3, row 0 at the top

  Image() = default;
  Image(int width, int height, Rgb background);

  void set(int x, int y, Rgb color);  // ignored outside the image
  Rgb at(int x, int y) const;
  void fill_rect(int x0, int y0, int x1, int y1, Rgb color);  // inclusive, clipped
  void fill_disc(double cx, double cy, double radius, Rgb color);
  // A segment `thickness` pixels wide (round ends).
  void draw_line(double x0, double y0, double x1, double y1, double thickness, Rgb color);
};

// The image as text for a terminal: each character is "▀" with the upper pixel as foreground
// and the lower as background colour (24-bit ANSI), one line per two pixel rows.
std::string terminal_text(const Image& image);

}  // namespace gammarl
