// The project's MJCF arm. Link lengths of a UR5 (d1 = 0.089159, a2 = 0.425, a3 = 0.39225,
// d4/d5/d6 = 0.10915/0.09465/0.0823 m), simplified so that every offset lies along its
// link: at q = 0 the arm stands straight up, shoulder_pan turns about z, shoulder_lift,
// elbow, wrist_1 and wrist_3 bend about y, wrist_2 turns about the wrist's own axis.
// Capsule links; joint limits +-pi (the elbow +-2.8 so the forearm cannot fold through the
// upper arm). The base is not a collision body (the upper arm's root overlaps it at q = 0);
// the table plane keeps the arm above it. The scene: the table as a plane at z = 0 and
// three fixed obstacles. <size>: only kinematics and collision detection run (no dynamics),
// so the solver's rows (njmax, default 500) are not needed; at 100 the model compiles in ~2 ms
// and mj_makeData fills 0.2 MB instead of 9 ms and 3.2 MB (measured 2026-12-24), which every
// reach environment paid; contacts keep MuJoCo's default room (nconmax 100).
#include "gammarl/envs/manipulator/arm_model.hpp"

namespace gammarl::manipulator {

const std::string& default_arm_mjcf() {
  static const std::string mjcf = R"(<mujoco model="gammarl_arm">
  <compiler angle="radian" autolimits="true"/>
  <option gravity="0 0 0"/>
  <size njmax="100" nconmax="100"/>
  <worldbody>
    <geom name="table" type="plane" size="2 2 0.01"/>
    <geom name="obstacle_box" type="box" pos="0.45 0.25 0.25" size="0.08 0.08 0.08"/>
    <geom name="obstacle_sphere" type="sphere" pos="-0.35 0.35 0.45" size="0.1"/>
    <geom name="obstacle_post" type="box" pos="0.3 -0.45 0.2" size="0.05 0.05 0.2"/>
    <body name="base">
      <geom name="base" type="cylinder" pos="0 0 0.03" size="0.07 0.03" contype="0" conaffinity="0"/>
      <body name="shoulder" pos="0 0 0.089159">
        <joint name="shoulder_pan" type="hinge" axis="0 0 1" range="-3.14159 3.14159"/>
        <geom name="shoulder" type="capsule" fromto="0 0 -0.01 0 0 0.01" size="0.055"/>
        <body name="upper_arm">
          <joint name="shoulder_lift" type="hinge" axis="0 1 0" range="-3.14159 3.14159"/>
          <geom name="upper_arm" type="capsule" fromto="0 0 0 0 0 0.425" size="0.05"/>
          <body name="forearm" pos="0 0 0.425">
            <joint name="elbow" type="hinge" axis="0 1 0" range="-2.8 2.8"/>
            <geom name="forearm" type="capsule" fromto="0 0 0 0 0 0.39225" size="0.04"/>
            <body name="wrist_1" pos="0 0 0.39225">
              <joint name="wrist_1" type="hinge" axis="0 1 0" range="-3.14159 3.14159"/>
              <geom name="wrist_1" type="capsule" fromto="0 0 0 0 0 0.10915" size="0.035"/>
              <body name="wrist_2" pos="0 0 0.10915">
                <joint name="wrist_2" type="hinge" axis="0 0 1" range="-3.14159 3.14159"/>
                <geom name="wrist_2" type="capsule" fromto="0 0 0 0 0 0.09465" size="0.03"/>
                <body name="wrist_3" pos="0 0 0.09465">
                  <joint name="wrist_3" type="hinge" axis="0 1 0" range="-3.14159 3.14159"/>
                  <geom name="wrist_3" type="capsule" fromto="0 0 0 0 0 0.0823" size="0.025"/>
                  <site name="end_effector" pos="0 0 0.0823"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
)";
  return mjcf;
}

}  // namespace gammarl::manipulator
