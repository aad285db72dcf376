#include "gammarl/envs/manipulator/arm_model.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "gammarl/core/error.hpp"

namespace gammarl::manipulator {
namespace {

// MuJoCo's default fatal-error handler prints "Press Enter to exit" and waits on stdin; a
// handler of ours turns the error into an exception (MuJoCo requires that it not return)
// so the CLI reports one line and exits. Installed once, before the first MuJoCo call.
[[noreturn]] void on_mujoco_error(const char* message) {
  throw std::runtime_error(fmt::format("MuJoCo error: {}", message));
}

// MuJoCo 2.2 parses MJCF from a file name; an in-memory text goes through its virtual
// file system.
std::shared_ptr<const mjModel> load(const std::string& text, const std::string& source) {
  install_mujoco_error_handler();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw UsageError(fmt::format("{}: the model file is empty", source));
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const char* name = "arm.xml";
  if (mj_makeEmptyFileVFS(&vfs, name, static_cast<int>(text.size())) != 0)
    throw UsageError(fmt::format("{}: cannot stage the model for MuJoCo", source));
  std::memcpy(vfs.filedata[mj_findFileVFS(&vfs, name)], text.data(), text.size());
  char error[1000] = "";
  mjModel* model = nullptr;
  try {
    model = mj_loadXML(name, &vfs, error, sizeof error);
  } catch (const std::runtime_error& e) {  // a fatal error, through on_mujoco_error
    mj_deleteVFS(&vfs);
    throw UsageError(fmt::format("{}: {}", source, e.what()));
  }
  mj_deleteVFS(&vfs);
  if (!model) throw UsageError(fmt::format("{}: MuJoCo cannot load it: {}", source, error));
  return std::shared_ptr<const mjModel>(
      model, [](const mjModel* m) { mj_deleteModel(const_cast<mjModel*>(m)); });
}

// Compiled models by their MJCF text. A model is immutable once compiled, so every arm of
// one text shares it (each keeps its own mjData): compiling the default arm takes ~25 ms,
// which a vector of reach environments, and `gammarl envs`, paid once per environment.
// Kept while some arm holds it.
std::shared_ptr<const mjModel> shared_model(const std::string& text, const std::string& source) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<const mjModel>> models;
  const std::lock_guard lock(mutex);
  std::weak_ptr<const mjModel>& slot = models[text];
  if (auto model = slot.lock()) return model;
  auto model = load(text, source);
  slot = model;
  return model;
}

}  // namespace

void install_mujoco_error_handler() {
  static const bool installed = [] {
    mju_user_error = on_mujoco_error;
    return true;
  }();
  (void)installed;
}

ArmModel::ArmModel(const ArmSpec& spec) {
  std::string text = spec.mjcf, source = "the arm model";
  if (!spec.mjcf_path.empty()) {
    std::ifstream in(spec.mjcf_path);
    if (!in) throw UsageError(fmt::format("arm model '{}' cannot be read", spec.mjcf_path));
    std::stringstream s;
    s << in.rdbuf();
    text = s.str();
    source = fmt::format("arm model '{}'", spec.mjcf_path);
  } else if (text.empty()) {
    text = default_arm_mjcf();
  }
  model_ = shared_model(text, source);
  const mjModel* m = model_.get();
  // The end effector is a site (MJCF) or, failing that, a body: URDF has no sites, and
  // MuJoCo turns each URDF link into a body of the same name.
  site_ = mj_name2id(m, mjOBJ_SITE, spec.end_effector_site.c_str());
  if (site_ < 0) {
    site_ = mj_name2id(m, mjOBJ_BODY, spec.end_effector_site.c_str());
    end_effector_is_body_ = site_ >= 0;
  }
  if (site_ < 0)
    throw UsageError(fmt::format("{} has no site or body '{}'", source, spec.end_effector_site));
  for (const auto& joint : spec.joints) {
    const int id = mj_name2id(m, mjOBJ_JOINT, joint.c_str());
    if (id < 0) throw UsageError(fmt::format("{} has no joint '{}'", source, joint));
    if (m->jnt_type[id] != mjJNT_HINGE && m->jnt_type[id] != mjJNT_SLIDE)
      throw UsageError(fmt::format("{}: joint '{}' is not a hinge or slide joint", source, joint));
    qpos_index_.push_back(m->jnt_qposadr[id]);
    const bool limited = m->jnt_limited[id];
    lower_.push_back(limited ? m->jnt_range[2 * id] : -mjPI);
    upper_.push_back(limited ? m->jnt_range[2 * id + 1] : mjPI);
  }
  data_ = mj_makeData(m);
}

ArmModel::ArmModel(const ArmModel& other)
    : model_(other.model_),
      site_(other.site_),
      end_effector_is_body_(other.end_effector_is_body_),
      qpos_index_(other.qpos_index_),
      lower_(other.lower_),
      upper_(other.upper_) {
  data_ = mj_makeData(model_.get());
}

ArmModel::~ArmModel() {
  if (data_) mj_deleteData(data_);
}

void ArmModel::set_configuration(const std::vector<double>& q) {
  if (static_cast<int>(q.size()) != joints())
    throw std::invalid_argument(
        fmt::format("arm: {} joint values for {} joints", q.size(), joints()));
  for (int j = 0; j < joints(); ++j) data_->qpos[qpos_index_[j]] = q[j];
  // Position kinematics and collision detection only: no dynamics are needed.
  mj_kinematics(model_.get(), data_);
  mj_collision(model_.get(), data_);
}

std::array<double, 3> ArmModel::end_effector() const {
  const double* p = (end_effector_is_body_ ? data_->xpos : data_->site_xpos) + 3 * site_;
  return {p[0], p[1], p[2]};
}

int ArmModel::contacts() const { return data_->ncon; }

std::vector<GeomPose> ArmModel::geoms() const {
  const mjModel* m = model_.get();
  std::vector<GeomPose> out(static_cast<size_t>(m->ngeom));
  for (int g = 0; g < m->ngeom; ++g) {
    GeomPose& p = out[static_cast<size_t>(g)];
    p.type = m->geom_type[g];
    std::copy_n(data_->geom_xpos + 3 * g, 3, p.position.begin());
    std::copy_n(data_->geom_xmat + 9 * g, 9, p.rotation.begin());
    std::copy_n(m->geom_size + 3 * g, 3, p.size.begin());
    std::copy_n(m->geom_rgba + 4 * g, 4, p.rgba.begin());
    p.is_arm = m->geom_bodyid[g] != 0;
  }
  return out;
}

bool ArmModel::in_collision() const {
  for (int i = 0; i < data_->ncon; ++i)
    if (data_->contact[i].dist < 0) return true;  // penetrating, not merely within margin
  return false;
}

std::vector<std::pair<std::string, std::string>> ArmModel::contact_pairs() const {
  std::vector<std::pair<std::string, std::string>> pairs;
  auto name = [&](int geom) {
    const char* n = mj_id2name(model_.get(), mjOBJ_GEOM, geom);
    return n ? std::string(n) : fmt::format("geom{}", geom);
  };
  for (int i = 0; i < data_->ncon; ++i)
    if (data_->contact[i].dist < 0)
      pairs.emplace_back(name(data_->contact[i].geom1), name(data_->contact[i].geom2));
  return pairs;
}

}  // namespace gammarl::manipulator
