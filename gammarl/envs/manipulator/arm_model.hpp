#pragma once
// A robot arm for path planning in configuration space, on MuJoCo (libmujoco-dev 2.2):
// forward kinematics to a named end-effector site and collision checks (arm against
// obstacles, and links that are not parent and child against each other), for a joint
// configuration q. MuJoCo's split is kept: one constant mjModel shared by every copy, one
// mjData per copy (so copies can run on different threads).
//
// The project's own arm (default_arm_mjcf()) is a 6-DOF arm with UR5-class link lengths;
// any MJCF file with hinge joints and a site can be used instead.
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

struct mjModel_;
struct mjData_;

namespace gammarl::manipulator {

struct ArmSpec {
  std::string mjcf;       // MJCF text (the default arm if empty)
  std::string mjcf_path;  // or a file to read it from
  std::string end_effector_site = "end_effector";
  std::vector<std::string> joints{"shoulder_pan", "shoulder_lift", "elbow",
                                  "wrist_1",      "wrist_2",       "wrist_3"};
};

// One geom where the arm now is, for drawing (envs/manipulator/render): MuJoCo's type
// (mjtGeom: plane 0, sphere 2, capsule 3, cylinder 5, box 6), world position and rotation
// (row-major 3x3), half sizes, colour.
struct GeomPose {
  int type = 0;
  std::array<double, 3> position{};
  std::array<double, 9> rotation{};
  std::array<double, 3> size{};
  std::array<float, 4> rgba{};
  bool is_arm = false;  // on a body below the world (moves with the joints)
};

class ArmModel {
 public:
  // Throws UsageError naming the file, the MuJoCo error, or the missing site or joint.
  explicit ArmModel(const ArmSpec& spec = {});
  // A copy with its own mjData, sharing the model.
  ArmModel(const ArmModel& other);
  ArmModel& operator=(const ArmModel&) = delete;
  ~ArmModel();

  int joints() const { return static_cast<int>(qpos_index_.size()); }
  double lower_limit(int joint) const { return lower_[joint]; }
  double upper_limit(int joint) const { return upper_[joint]; }

  // Places the arm at q (joints() values, radians) and computes kinematics and contacts.
  void set_configuration(const std::vector<double>& q);
  std::array<double, 3> end_effector() const;  // world position (m) of the site
  bool in_collision() const;                   // any penetrating contact
  int contacts() const;
  // Names of the geoms in each penetrating contact, for diagnostics and tests.
  std::vector<std::pair<std::string, std::string>> contact_pairs() const;
  // Every geom at the current configuration.
  std::vector<GeomPose> geoms() const;

 private:
  std::shared_ptr<const mjModel_> model_;
  mjData_* data_ = nullptr;
  int site_ = -1;  // the end effector: a site, or a body (URDF)
  bool end_effector_is_body_ = false;
  std::vector<int> qpos_index_;
  std::vector<double> lower_, upper_;
};

// The project's arm and scene: a 6-DOF arm on a table plane with three obstacles.
const std::string& default_arm_mjcf();

// Makes MuJoCo's fatal errors exceptions (std::runtime_error with MuJoCo's message) instead
// of its default "Press Enter to exit" and exit(). Called by ArmModel; idempotent.
void install_mujoco_error_handler();

}  // namespace gammarl::manipulator
