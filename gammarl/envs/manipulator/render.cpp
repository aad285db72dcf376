#include "gammarl/envs/manipulator/render.hpp"

#include <algorithm>
#include <cmath>

namespace gammarl::manipulator {
namespace {

constexpr double kHalfWidth = 0.8;  // metres from the view's centre to its edge
constexpr Rgb kBackground{245, 245, 240}, kFloor{160, 140, 110}, kObstacle{120, 120, 130},
    kArm{40, 70, 160}, kGoal{30, 170, 60}, kHit{210, 40, 40}, kEffector{240, 140, 20},
    kDivider{200, 200, 200};

// Projects world (x, y, z) into one view: axis 1 (z for the side view, y for the top view)
// points up the image. Side view centred at z = 0.6, top view at y = 0.
struct View {
  int left, pixels;
  int up;  // 2: z, 1: y
  double centre_up;
  double scale() const { return pixels / (2 * kHalfWidth); }
  double px(const std::array<double, 3>& p) const { return left + (p[0] + kHalfWidth) * scale(); }
  double py(const std::array<double, 3>& p) const {
    return (centre_up + kHalfWidth - p[static_cast<size_t>(up)]) * scale();
  }
};

std::array<double, 3> along(const GeomPose& g, double t) {  // the geom's z axis, t metres
  return {g.position[0] + t * g.rotation[2], g.position[1] + t * g.rotation[5],
          g.position[2] + t * g.rotation[8]};
}

void draw_geom(Image& image, const View& v, const GeomPose& g) {
  const Rgb color = g.is_arm ? kArm : kObstacle;
  const double s = v.scale();
  switch (g.type) {
    case 0:  // plane: the floor, a line in the side view
      if (v.up == 2) image.fill_rect(v.left, static_cast<int>(v.py(g.position)), v.left + v.pixels - 1,
                                     v.pixels - 1, kFloor);
      break;
    case 2:  // sphere
      image.fill_disc(v.px(g.position), v.py(g.position), g.size[0] * s, color);
      break;
    case 3:    // capsule: radius, half length along z
    case 5: {  // cylinder (drawn with round ends: close enough for a picture)
      const auto a = along(g, -g.size[1]), b = along(g, g.size[1]);
      image.draw_line(v.px(a), v.py(a), v.px(b), v.py(b), 2 * g.size[0] * s, color);
      break;
    }
    case 6: {  // box: the bounding rectangle of its projected corners
      double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
      for (int corner = 0; corner < 8; ++corner) {
        std::array<double, 3> p = g.position;
        for (int k = 0; k < 3; ++k) {
          const double sign = ((corner >> k) & 1) ? 1.0 : -1.0;
          for (int r = 0; r < 3; ++r) p[static_cast<size_t>(r)] += sign * g.size[static_cast<size_t>(k)] * g.rotation[static_cast<size_t>(3 * r + k)];
        }
        x0 = std::min(x0, v.px(p)), x1 = std::max(x1, v.px(p));
        y0 = std::min(y0, v.py(p)), y1 = std::max(y1, v.py(p));
      }
      image.fill_rect(static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(x1), static_cast<int>(y1), color);
      break;
    }
    default:  // other types: a dot where the geom is
      image.fill_disc(v.px(g.position), v.py(g.position), 2, color);
  }
}

}  // namespace

Image render_reach(const ArmModel& arm, const std::array<double, 3>& goal, double goal_tolerance,
                   int pixels) {
  Image image(2 * pixels, pixels, kBackground);
  const auto geoms = arm.geoms();
  const std::array<double, 3> effector = arm.end_effector();
  const View views[2] = {{0, pixels, 2, 0.6}, {pixels, pixels, 1, 0.0}};
  for (const View& v : views) {
    // Obstacles first, the arm over them; in the top view the floor is not drawn.
    for (const bool arm_part : {false, true})
      for (const GeomPose& g : geoms)
        if (g.is_arm == arm_part) draw_geom(image, v, g);
    const double r = std::max(3.0, goal_tolerance * v.scale());
    image.fill_disc(v.px(goal), v.py(goal), r, arm.in_collision() ? kHit : kGoal);
    image.fill_disc(v.px(effector), v.py(effector), 3, kEffector);
  }
  image.fill_rect(pixels, 0, pixels, pixels - 1, kDivider);
  return image;
}

}  // namespace gammarl::manipulator
