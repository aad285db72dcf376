#pragma once
// A picture of the reach task: two orthographic projections side by side, the side view
// (x to the right, z up) and the top view (x to the right, y up), 1.6 m across each. The
// arm's links are drawn as thick segments, obstacles in grey, the goal as a green disc (red
// once the arm is in collision), the end effector in orange.
#include <array>

#include "gammarl/core/image.hpp"
#include "gammarl/envs/manipulator/arm_model.hpp"

namespace gammarl::manipulator {

// `pixels`: the height of each view (and its width); the image is 2 x pixels wide.
Image render_reach(const ArmModel& arm, const std::array<double, 3>& goal, double goal_tolerance,
                   int pixels = 160);

}  // namespace gammarl::manipulator
