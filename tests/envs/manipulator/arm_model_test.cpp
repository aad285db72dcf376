#include "gammarl/envs/manipulator/arm_model.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <numbers>

#include "gammarl/core/error.hpp"

namespace gammarl::manipulator {
namespace {

constexpr double kPi = std::numbers::pi;
// Link lengths of the default arm (UR5's): base to shoulder, upper arm, forearm, wrists.
constexpr double d1 = 0.089159, a2 = 0.425, a3 = 0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823;

void expect_at(ArmModel& arm, const std::vector<double>& q, double x, double y, double z) {
  arm.set_configuration(q);
  const auto p = arm.end_effector();
  EXPECT_NEAR(p[0], x, 1e-9);
  EXPECT_NEAR(p[1], y, 1e-9);
  EXPECT_NEAR(p[2], z, 1e-9);
}

// Hand-computed: bending about y by theta turns the link direction (0, 0, 1) into
// (sin theta, 0, cos theta); the pan about z turns x into y.
TEST(ArmModel, ForwardKinematicsByHand) {
  ArmModel arm;
  ASSERT_EQ(arm.joints(), 6);
  const double reach = a2 + a3 + d4 + d5 + d6;
  expect_at(arm, {0, 0, 0, 0, 0, 0}, 0, 0, d1 + reach);          // straight up
  expect_at(arm, {0, kPi / 2, 0, 0, 0, 0}, reach, 0, d1);        // horizontal along +x
  expect_at(arm, {kPi / 2, kPi / 2, 0, 0, 0, 0}, 0, reach, d1);  // panned to +y
  expect_at(arm, {0, kPi / 2, -kPi / 2, 0, 0, 0}, a2, 0, d1 + a3 + d4 + d5 + d6);  // elbow up
  expect_at(arm, {0, kPi / 2, -kPi / 2, kPi / 2, 0, 0}, a2 + d4 + d5 + d6, 0, d1 + a3);
  // wrist_2 turns about the wrist's own axis: the end effector does not move.
  expect_at(arm, {0, kPi / 2, -kPi / 2, kPi / 2, 1.3, 0}, a2 + d4 + d5 + d6, 0, d1 + a3);
  // wrist_3 bends the last link: with the wrist along +x, +theta about y points it down.
  const double t = 0.4;
  expect_at(arm, {0, kPi / 2, -kPi / 2, kPi / 2, 0, t}, a2 + d4 + d5 + d6 * std::cos(t), 0,
            d1 + a3 - d6 * std::sin(t));
}

TEST(ArmModel, CollisionsWithTableObstacleAndItself) {
  ArmModel arm;
  arm.set_configuration({0, 0, 0, 0, 0, 0});
  EXPECT_FALSE(arm.in_collision());
  arm.set_configuration({0, kPi / 2, 0, 0, 0, 0});  // horizontal, just above the table
  EXPECT_FALSE(arm.in_collision());
  arm.set_configuration({0, 2.0, 0, 0, 0, 0});  // the elbow goes below the table
  EXPECT_TRUE(arm.in_collision());
  // Straight arm aimed at the box's centre (0.45, 0.25, 0.25).
  const double pan = std::atan2(0.25, 0.45), lift = std::atan2(std::hypot(0.45, 0.25), 0.25 - d1);
  arm.set_configuration({pan, lift, 0, 0, 0, 0});
  EXPECT_TRUE(arm.in_collision());
  bool hit_box = false;
  for (const auto& [a, b] : arm.contact_pairs())
    hit_box |= a == "obstacle_box" || b == "obstacle_box";
  EXPECT_TRUE(hit_box);
  arm.set_configuration({pan + 0.6, lift, 0, 0, 0, 0});  // turned away from it
  EXPECT_FALSE(arm.in_collision());
  // Elbow folded, wrist bent back: wrist_2 meets the upper arm (links not parent and child).
  arm.set_configuration({0, 0, 2.8, -3.13, 0, 0});
  EXPECT_TRUE(arm.in_collision());
  bool self = false;
  for (const auto& [a, b] : arm.contact_pairs())
    self |= (a == "upper_arm" && b == "wrist_2") || (a == "wrist_2" && b == "upper_arm");
  EXPECT_TRUE(self);
}

TEST(ArmModel, JointLimitsFromTheModel) {
  ArmModel arm;
  EXPECT_NEAR(arm.lower_limit(2), -2.8, 1e-12);
  EXPECT_NEAR(arm.upper_limit(2), 2.8, 1e-12);
  EXPECT_NEAR(arm.upper_limit(0), 3.14159, 1e-12);
}

TEST(ArmModel, CopiesShareTheModelButNotTheState) {
  ArmModel a;
  ArmModel b(a);
  a.set_configuration({0, kPi / 2, 0, 0, 0, 0});
  b.set_configuration({0, 0, 0, 0, 0, 0});
  EXPECT_NEAR(a.end_effector()[2], d1, 1e-9);
  EXPECT_GT(b.end_effector()[2], 1.0);
}

std::string error_of(const ArmSpec& spec) {
  try {
    ArmModel arm(spec);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

// A URDF arm (MuJoCo 2.2 imports URDF): two revolute joints, a 0.5 m column and a 0.4 m
// link, the end effector a link (URDF has no sites). fusestatic=false keeps the fixed
// tool link as its own body. Hand-computed: the tool is at (0.4 cos q1 cos q2,
// 0.4 sin q1 cos q2, 0.5 - 0.4 sin q2).
TEST(ArmModel, LoadsAUrdfArmWithALinkAsEndEffector) {
  const std::string urdf = R"(<robot name="two_link">
  <mujoco><compiler fusestatic="false" discardvisual="true"/></mujoco>
  <link name="base"/>
  <link name="column"><collision><origin xyz="0 0 0.25"/><geometry><cylinder radius="0.03" length="0.4"/></geometry></collision>
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="arm"><collision><origin xyz="0.2 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.02" length="0.3"/></geometry></collision>
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool"><inertial><mass value="0.1"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="pan" type="revolute"><parent link="base"/><child link="column"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="lift" type="revolute"><parent link="column"/><child link="arm"/><origin xyz="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="tip" type="fixed"><parent link="arm"/><child link="tool"/><origin xyz="0.4 0 0"/></joint>
</robot>)";
  ArmSpec spec;
  spec.mjcf = urdf;
  spec.end_effector_site = "tool";
  spec.joints = {"pan", "lift"};
  ArmModel arm(spec);
  ASSERT_EQ(arm.joints(), 2);
  EXPECT_NEAR(arm.lower_limit(1), -1.5, 1e-9);
  for (const auto& q :
       std::vector<std::vector<double>>{{0, 0}, {kPi / 2, 0}, {0.3, 0.7}, {-1.0, -0.4}}) {
    arm.set_configuration(q);
    const auto p = arm.end_effector();
    EXPECT_NEAR(p[0], 0.4 * std::cos(q[0]) * std::cos(q[1]), 1e-6);
    EXPECT_NEAR(p[1], 0.4 * std::sin(q[0]) * std::cos(q[1]), 1e-6);
    EXPECT_NEAR(p[2], 0.5 - 0.4 * std::sin(q[1]), 1e-6);
  }
}

TEST(ArmModel, BadModelsNameTheProblem) {
  ArmSpec missing_site;
  missing_site.end_effector_site = "gripper";
  EXPECT_EQ(error_of(missing_site), "the arm model has no site or body 'gripper'");
  ArmSpec missing_joint;
  missing_joint.joints = {"shoulder_pan", "knee"};
  EXPECT_EQ(error_of(missing_joint), "the arm model has no joint 'knee'");
  ArmSpec bad_xml;
  bad_xml.mjcf = "<mujoco><worldbody><body></mujoco>";
  EXPECT_NE(error_of(bad_xml).find("MuJoCo cannot load it"), std::string::npos);
  ArmSpec no_file;
  no_file.mjcf_path = "/nonexistent/arm.xml";
  EXPECT_EQ(error_of(no_file), "arm model '/nonexistent/arm.xml' cannot be read");
}

TEST(ArmModel, MujocoFatalErrorsBecomeExceptions) {
  install_mujoco_error_handler();
  EXPECT_THROW(mju_error("a test error"), std::runtime_error);
}

TEST(ArmModel, AnEmptyModelFileIsAUsageError) {
  ArmSpec spec;
  spec.mjcf = "  \n";
  EXPECT_THROW(ArmModel{spec}, UsageError);
}

}  // namespace
}  // namespace gammarl::manipulator
