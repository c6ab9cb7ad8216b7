#include "sim/vehicle_model.hpp"

#include "sim/mesh_loader.hpp"

#include <Eigen/Eigenvalues>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#ifndef APFSIM_ASSET_DIR
#error "APFSIM_ASSET_DIR must be defined by the build"
#endif

namespace apfsim::sim {

namespace fs = std::filesystem;

std::string default_urdf_path() { return std::string(APFSIM_ASSET_DIR) + "/kopterworx/kopterworx.urdf"; }

namespace {

Status err(const std::string& file, const std::string& what) {
  return Status::Error(Status::Code::kInvalidInput, file + ": " + what);
}

Eigen::Isometry3d to_iso(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  X.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return X;
}

// Pose of every link in the root link frame, following fixed joints only.
Status link_poses(const urdf::ModelInterface& model, const std::string& file,
                  std::map<std::string, Eigen::Isometry3d>* poses) {
  const auto root = model.getRoot();
  if (!root) return err(file, "URDF has no root link");
  std::vector<urdf::LinkConstSharedPtr> stack{root};
  (*poses)[root->name] = Eigen::Isometry3d::Identity();
  while (!stack.empty()) {
    auto link = stack.back();
    stack.pop_back();
    for (const auto& child : link->child_links) {
      const auto& joint = child->parent_joint;
      if (!joint) continue;
      if (joint->type != urdf::Joint::FIXED) {
        return err(file, "joint '" + joint->name + "' is not fixed; apfsim vehicles are one rigid body");
      }
      (*poses)[child->name] = (*poses)[link->name] * to_iso(joint->parent_to_joint_origin_transform);
      stack.push_back(child);
    }
  }
  return Status::Ok();
}

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

using LinkPoses = std::map<std::string, Eigen::Isometry3d>;

// Mass, centre of mass (root frame) and inertia about it of all links with
// inertials; the inertia must be diagonal in the root link axes.
Status mass_properties(const urdf::ModelInterface& model, LinkPoses& X_RL, const std::string& urdf_path,
                       VehicleModel* out, Vec3* com_R_out) {
  double mass = 0.0;
  Vec3 com_R = Vec3::Zero();
  for (const auto& [name, link] : model.links_) {
    if (!link->inertial) continue;
    const double m = link->inertial->mass;
    if (!finite_positive(m)) return err(urdf_path, "link '" + name + "': inertial mass must be positive");
    mass += m;
    com_R += m * (X_RL[name] * to_iso(link->inertial->origin)).translation();
  }
  if (!(mass > 0.0)) return err(urdf_path, "no link has an <inertial> with positive mass");
  com_R /= mass;
  Mat3 inertia = Mat3::Zero();
  for (const auto& [name, link] : model.links_) {
    if (!link->inertial) continue;
    const auto& I = *link->inertial;
    Mat3 Ii;
    Ii << I.ixx, I.ixy, I.ixz, I.ixy, I.iyy, I.iyz, I.ixz, I.iyz, I.izz;
    if (!Ii.allFinite()) return err(urdf_path, "link '" + name + "': inertia is not finite");
    const Eigen::Isometry3d X = X_RL[name] * to_iso(I.origin);
    const Mat3 R = X.linear();
    const Vec3 r = X.translation() - com_R;
    inertia += R * Ii * R.transpose() + I.mass * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
  }
  Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia);
  if (eig.eigenvalues().minCoeff() <= 0.0) return err(urdf_path, "inertia tensor is not positive definite");
  const double off = (inertia - Mat3(inertia.diagonal().asDiagonal())).cwiseAbs().maxCoeff();
  if (off > 1e-6 * inertia.diagonal().maxCoeff()) {
    return err(urdf_path, "inertia about the centre of mass must be diagonal in the root link axes");
  }
  out->params.mass_kg = mass;
  out->params.inertia_B_kgm2 = inertia;
  *com_R_out = com_R;
  return Status::Ok();
}

// One collision primitive as a Shape in B, and its half extents in its own
// frame; an error for mesh geometry.
Status collision_shape(const urdf::Collision& col, const std::string& link, const std::string& urdf_path,
                       VehicleCollision* vc, Vec3* half) {
  switch (col.geometry->type) {
    case urdf::Geometry::BOX: {
      auto b = std::dynamic_pointer_cast<urdf::Box>(col.geometry);
      vc->shape.kind = Shape::Kind::kBox;
      vc->shape.box_size_m = Vec3(b->dim.x, b->dim.y, b->dim.z);
      *half = 0.5 * vc->shape.box_size_m;
      return Status::Ok();
    }
    case urdf::Geometry::CYLINDER: {
      auto c = std::dynamic_pointer_cast<urdf::Cylinder>(col.geometry);
      vc->shape.kind = Shape::Kind::kCylinder;
      vc->shape.radius_m = c->radius;
      vc->shape.height_m = c->length;
      *half = Vec3(c->radius, c->radius, 0.5 * c->length);
      return Status::Ok();
    }
    case urdf::Geometry::SPHERE: {
      auto s = std::dynamic_pointer_cast<urdf::Sphere>(col.geometry);
      vc->shape.kind = Shape::Kind::kSphere;
      vc->shape.radius_m = s->radius;
      *half = Vec3::Constant(s->radius);
      return Status::Ok();
    }
    default:
      return err(urdf_path, "link '" + link + "': only box, cylinder and sphere collision geometry is supported");
  }
}

// Every collision primitive in B, and the half extents of their AABB.
template <class PoseInB>
Status collision_geometry(const urdf::ModelInterface& model, PoseInB&& X_BL, const std::string& urdf_path,
                          VehicleModel* out) {
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (const auto& [name, link] : model.links_) {
    for (const auto& col : link->collision_array) {
      if (!col || !col->geometry) continue;
      VehicleCollision vc;
      vc.link = name;
      vc.shape.X_WS = X_BL(name) * to_iso(col->origin);
      Vec3 half = Vec3::Zero();
      if (Status st = collision_shape(*col, name, urdf_path, &vc, &half); !st.ok()) return st;
      if (!(half.allFinite() && half.minCoeff() > 0.0)) {
        return err(urdf_path, "link '" + name + "': collision geometry must have positive finite size");
      }
      // Conservative AABB of the rotated primitive in B.
      const Mat3 R = vc.shape.X_WS.linear().cwiseAbs();
      const Vec3 c = vc.shape.X_WS.translation();
      lo = lo.cwiseMin(c - R * half);
      hi = hi.cwiseMax(c + R * half);
      out->collision.push_back(vc);
    }
  }
  if (out->collision.empty()) return err(urdf_path, "no <collision> geometry: the vehicle could never collide");
  out->params.half_extents_m = 0.5 * (hi - lo);
  return Status::Ok();
}

// The root link's visual mesh (optional), in B.
Status visual_mesh(const urdf::ModelInterface& model, const Eigen::Isometry3d& X_B_root, const std::string& urdf_path,
                   VehicleModel* out) {
  const fs::path dir = fs::path(urdf_path).parent_path();
  const auto root = model.getRoot();
  if (!(root->visual && root->visual->geometry && root->visual->geometry->type == urdf::Geometry::MESH)) {
    return Status::Ok();
  }
  auto m = std::dynamic_pointer_cast<urdf::Mesh>(root->visual->geometry);
  std::string fname = m->filename;
  const std::string pkg = "package://";
  if (fname.rfind("file://", 0) == 0) fname = fname.substr(7);
  if (fname.rfind(pkg, 0) == 0) fname = fname.substr(fname.find('/', pkg.size()) + 1);
  const fs::path p = fs::path(fname).is_absolute() ? fs::path(fname) : dir / fname;
  out->visual_mesh_path = p.string();
  if (Status s = load_mesh(p.string(), m->scale.x, &out->visual_mesh); !s.ok()) {
    return err(urdf_path, "visual mesh: " + s.message);
  }
  const Eigen::Isometry3d X = X_B_root * to_iso(root->visual->origin);
  for (auto& v : out->visual_mesh.vertices_m) v = (X * v.cast<double>()).cast<float>();
  return Status::Ok();
}

}  // namespace

Status load_urdf_model(const std::string& urdf_path, VehicleModel* out) {
  *out = VehicleModel{};
  out->urdf_path = urdf_path;
  std::ifstream in(urdf_path);
  if (!in) return err(urdf_path, "URDF file not found or unreadable");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string xml = ss.str();
  if (xml.find("<robot") == std::string::npos) return err(urdf_path, "not a URDF file (no <robot> element)");
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) return err(urdf_path, "URDF could not be parsed (malformed XML or invalid robot description)");
  out->name = model->getName();

  LinkPoses X_RL;  // link frame in root frame
  if (Status s = link_poses(*model, urdf_path, &X_RL); !s.ok()) return s;
  Vec3 com_R = Vec3::Zero();
  if (Status s = mass_properties(*model, X_RL, urdf_path, out, &com_R); !s.ok()) return s;

  // Body frame B: root link axes, origin at the CoM.
  auto X_BL = [&](const std::string& link) {
    Eigen::Isometry3d X = X_RL[link];
    X.translation() -= com_R;
    return X;
  };
  out->link_poses_B.clear();
  for (const auto& [name, link] : model->links_) out->link_poses_B[name] = X_BL(name);
  if (Status s = collision_geometry(*model, X_BL, urdf_path, out); !s.ok()) return s;

  // Lidar mount.
  if (model->links_.count("lidar") == 0) return err(urdf_path, "no link named 'lidar' (the sensor mount)");
  out->params.p_B_lidar_m = X_BL("lidar").translation();
  return visual_mesh(*model, X_BL(model->getRoot()->name), urdf_path, out);
}

Status apply_rotor_constants(const RotorConstants& rotors, VehicleModel* out) {
  out->params.rotors.clear();
  const std::string& rp = rotors.source;
  out->params.linear_drag_Nspm = rotors.linear_drag_Nspm;
  RotorParams proto;
  proto.thrust_max_N = rotors.thrust_max_N;
  proto.time_constant_s = rotors.time_constant_s;
  proto.drag_torque_coeff_m = rotors.drag_torque_coeff_m;
  if (!(finite_positive(proto.thrust_max_N) && finite_positive(proto.time_constant_s) &&
        finite_positive(proto.drag_torque_coeff_m) && rotors.linear_drag_Nspm.allFinite() &&
        rotors.linear_drag_Nspm.minCoeff() >= 0.0)) {
    return err(rp, "rotor constants must be positive and finite (linear drag >= 0)");
  }
  if (rotors.spin_dir.size() < 3) return err(rp, "rotors: expected at least 3 rotor links");
  for (const auto& [link, spin] : rotors.spin_dir) {
    if (spin != 1 && spin != -1) return err(rp, "rotors." + link + ": expected ccw or cw");
    if (out->link_poses_B.count(link) == 0) return err(rp, "rotors." + link + ": no such link in " + out->urdf_path);
    RotorParams r = proto;
    r.p_B_m = out->link_poses_B.at(link).translation();
    r.spin_dir = spin;
    out->params.rotors.push_back(r);
  }
  const double hover_fraction = out->params.mass_kg * kGravity_mps2 / (proto.thrust_max_N * out->params.rotors.size());
  if (hover_fraction > 0.9) {
    return err(rp, "thrust_max_N: the rotors cannot lift the vehicle with a control margin (hover needs " +
                       std::to_string(static_cast<int>(hover_fraction * 100)) + "% of max thrust)");
  }
  return Status::Ok();
}

Status load_vehicle_model(const std::string& urdf_path, const RotorConstants& rotors, VehicleModel* out) {
  if (Status s = load_urdf_model(urdf_path, out); !s.ok()) return s;
  return apply_rotor_constants(rotors, out);
}

}  // namespace apfsim::sim
