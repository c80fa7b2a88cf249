#include "pivotal/models/robot_model.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <filesystem>
#include <algorithm>
#include <tuple>
#include <map>

#include "pivotal/models/error.h"
#include "pivotal/models/io.h"

extern "C" const char pivotal_hrp2_urdf[];
extern "C" const char pivotal_hrp2_urdf_end[];

namespace pivotal::models {

namespace {

Eigen::Isometry3d iso(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  double w, x, y, z;
  p.rotation.getQuaternion(x, y, z, w);
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

}  // namespace

int RobotModel::find(const std::string& link) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == link) return static_cast<int>(i);
  return -1;
}

std::vector<Eigen::Isometry3d> RobotModel::zero_pose_X_RL() const {
  std::vector<Eigen::Isometry3d> X(links.size(), Eigen::Isometry3d::Identity());
  for (std::size_t i = 1; i < links.size(); ++i) X[i] = X[static_cast<std::size_t>(links[i].parent)] * links[i].X_PJ;
  return X;
}

bool boxes_overlap(const OrientedBox& a, const OrientedBox& b) {
  // b's axes and centre in a's frame; a tiny term keeps parallel edges' cross products
  // (near zero) from deciding.
  const Eigen::Matrix3d R = a.R_WB.transpose() * b.R_WB;
  const Eigen::Vector3d t = a.R_WB.transpose() * (b.centre_W - a.centre_W);
  const Eigen::Matrix3d absR = R.cwiseAbs().array() + 1e-12;
  const Eigen::Vector3d& ea = a.half_m;
  const Eigen::Vector3d& eb = b.half_m;
  for (int i = 0; i < 3; ++i)  // a's faces
    if (std::abs(t[i]) >= ea[i] + eb.dot(absR.row(i))) return false;
  for (int j = 0; j < 3; ++j)  // b's faces
    if (std::abs(t.dot(R.col(j))) >= ea.dot(absR.col(j)) + eb[j]) return false;
  for (int i = 0; i < 3; ++i)  // edge pairs: a_i x b_j
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ea[i1] * absR(i2, j) + ea[i2] * absR(i1, j);
      const double rb = eb[j1] * absR(i, j2) + eb[j2] * absR(i, j1);
      if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) >= ra + rb) return false;
    }
  return true;
}

std::vector<RobotShape> robot_boxes_W(const RobotModel& robot, const std::map<std::string, double>& q_rad) {
  std::vector<Eigen::Isometry3d> X(robot.links.size(), Eigen::Isometry3d::Identity());
  for (std::size_t i = 1; i < robot.links.size(); ++i) {
    const RobotLink& l = robot.links[i];
    Eigen::Isometry3d X_PL = l.X_PJ;
    if (l.type == RobotLink::Joint::Revolute) {
      const auto it = q_rad.find(l.joint);
      if (it != q_rad.end()) X_PL.rotate(Eigen::AngleAxisd(it->second, l.axis_J));
    }
    X[i] = X[static_cast<std::size_t>(l.parent)] * X_PL;
  }
  // The soles' midpoint to the origin, on the floor.
  Eigen::Vector3d mid = Eigen::Vector3d::Zero();
  if (robot.l_sole >= 0 && robot.r_sole >= 0)
    mid = 0.5 * (X[static_cast<std::size_t>(robot.l_sole)].translation() + X[static_cast<std::size_t>(robot.r_sole)].translation());
  // How many hands each link leads to (is an ancestor of, or is); a link leading to none
  // takes the count of its nearest ancestor that leads to one (a finger: its hand's).
  std::vector<int> hands(robot.links.size(), 0);
  for (const int h : {robot.r_hand, robot.l_hand})
    for (int k = h; k >= 0; k = robot.links[static_cast<std::size_t>(k)].parent) ++hands[static_cast<std::size_t>(k)];
  std::vector<int> arm_of(robot.links.size(), 0);
  for (std::size_t i = 0; i < robot.links.size(); ++i) {
    int k = static_cast<int>(i);
    while (k >= 0 && hands[static_cast<std::size_t>(k)] == 0) k = robot.links[static_cast<std::size_t>(k)].parent;
    arm_of[i] = k >= 0 && hands[static_cast<std::size_t>(k)] == 1;
  }
  std::vector<RobotShape> out;
  for (std::size_t i = 0; i < robot.links.size(); ++i)
    for (const RobotVisual& v : robot.links[i].visuals) {
      OrientedBox b;
      switch (v.shape) {
        case RobotVisual::Shape::Box: b.half_m = v.size_m / 2; break;
        case RobotVisual::Shape::Cylinder: b.half_m = {v.radius_m, v.radius_m, v.length_m / 2}; break;
        case RobotVisual::Shape::Sphere: b.half_m = Eigen::Vector3d::Constant(v.radius_m); break;
        case RobotVisual::Shape::Mesh: continue;
      }
      const Eigen::Isometry3d X_WV = X[i] * v.X_LV;
      b.centre_W = X_WV.translation() - mid;
      b.R_WB = X_WV.linear();
      out.push_back({robot.links[i].name, b, arm_of[i] != 0});
    }
  return out;
}

std::vector<int> RobotModel::actuated() const {
  std::vector<int> a;
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].type == RobotLink::Joint::Revolute) a.push_back(static_cast<int>(i));
  return a;
}

namespace {

// urdfdom's diagnostics (console_bridge), kept instead of printed: an error it logs means
// it refused part of the description and went on without it (a <mass value="nan"/> drops
// the link's whole inertial), which Pivotal refuses rather than simulate another robot.
class UrdfdomLog : public console_bridge::OutputHandler {
 public:
  UrdfdomLog() { console_bridge::useOutputHandler(this); }
  ~UrdfdomLog() override { console_bridge::restorePreviousOutputHandler(); }
  UrdfdomLog(const UrdfdomLog&) = delete;
  UrdfdomLog& operator=(const UrdfdomLog&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

}  // namespace

RobotModel parse_robot_urdf(const std::string& text, const std::string& source) {
  if (text.size() > kMaxRobotDescriptionBytes)
    throw InputError(source, 0, 0, "is " + std::to_string(text.size()) + " bytes (expected at most " +
                                       std::to_string(kMaxRobotDescriptionBytes) + ": a humanoid's URDF is 20-200 kB)");
  urdf::ModelInterfaceSharedPtr m;
  std::string urdfdom_error;
  {
    UrdfdomLog log;
    m = urdf::parseURDF(text);
    urdfdom_error = log.first_error;
  }
  if (!urdfdom_error.empty()) {
    while (!urdfdom_error.empty() && (urdfdom_error.back() == '\n' || urdfdom_error.back() == ' ')) urdfdom_error.pop_back();
    // urdfdom names no line; it quotes the value it refused in brackets ("mass [nan] is
    // not a float"): the line is that of the one attribute holding it, when only one does.
    int line = 0;
    if (const auto a = urdfdom_error.find('['), b = urdfdom_error.find(']', a); a != std::string::npos && b != std::string::npos && b > a + 1) {
      const std::string quoted = "\"" + urdfdom_error.substr(a + 1, b - a - 1) + "\"";
      const auto at = text.find(quoted);
      if (at != std::string::npos && text.find(quoted, at + 1) == std::string::npos)
        line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    }
    throw InputError(source, line, 0, "urdfdom: " + urdfdom_error + (m ? " (it would drop that part and go on; expected a description it reads whole)" : ""));
  }
  if (!m) throw InputError(source, 0, 0, "is not a valid URDF (expected a <robot> with one tree of links and joints)");
  const urdf::LinkConstSharedPtr root = m->getRoot();
  if (!root) throw InputError(source, 0, 0, "has no root link (expected one tree)");
  if (m->links_.size() > kMaxRobotLinks)
    throw InputError(source, 0, 0, "has " + std::to_string(m->links_.size()) + " links (expected at most " +
                                       std::to_string(kMaxRobotLinks) + ": a humanoid has 30-60)");
  RobotModel r;
  r.name = m->getName();
  r.source = source;
  // Depth first, parents before children, without recursion (a description's depth is
  // the robot's business, not the stack's): each link's children go on the stack in
  // reverse of the order they are taken in.
  std::vector<std::pair<urdf::LinkConstSharedPtr, int>> pending = {{root, -1}};
  while (!pending.empty()) {
    const auto [l, parent] = pending.back();
    pending.pop_back();
    RobotLink link;
    link.name = l->name;
    link.parent = parent;
    if (parent >= 0) {
      const urdf::JointConstSharedPtr& j = l->parent_joint;
      link.joint = j->name;
      link.X_PJ = iso(j->parent_to_joint_origin_transform);
      switch (j->type) {
        case urdf::Joint::FIXED: link.type = RobotLink::Joint::Fixed; break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS: link.type = RobotLink::Joint::Revolute; break;
        default:
          throw InputError(source, 0, 0, "joint '" + j->name +
                                             "' is neither revolute, continuous nor fixed (expected a humanoid's joints)");
      }
      const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
      if (link.type == RobotLink::Joint::Revolute) {
        if (!(axis.norm() > 1e-9)) throw InputError(source, 0, 0, "joint '" + j->name + "' has an axis of zero length");
        link.axis_J = axis.normalized();
        if (j->limits) {
          link.lower_rad = j->limits->lower;
          link.upper_rad = j->limits->upper;
          link.effort_Nm = j->limits->effort;
          link.velocity_radps = j->limits->velocity;
        }
        if (j->type == urdf::Joint::CONTINUOUS || !(link.upper_rad > link.lower_rad)) {
          link.lower_rad = -M_PI;
          link.upper_rad = M_PI;
        }
      }
    }
    if (l->inertial) {
      const auto& in = *l->inertial;
      if (!(in.mass >= 0.0) || !std::isfinite(in.mass))
        throw InputError(source, 0, 0, "link '" + l->name + "' has a negative or non-finite mass");
      link.mass_kg = in.mass;
      const Eigen::Isometry3d X_LI = iso(in.origin);
      link.com_L = X_LI.translation();
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      link.inertia_com_L = X_LI.linear() * I * X_LI.linear().transpose();
      if (link.mass_kg > 0.0) {
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(link.inertia_com_L);
        const Eigen::Vector3d e = es.eigenvalues();
        if (!(e.minCoeff() > 0.0) || e[0] + e[1] < e[2] * (1 - 1e-9))
          throw InputError(source, 0, 0, "link '" + l->name +
                                             "' has an inertia that is not positive definite or breaks the triangle "
                                             "inequality (expected a physical rigid body)");
      }
    }
    for (const auto& v : l->visual_array) {
      if (!v || !v->geometry) continue;
      RobotVisual vis;
      vis.X_LV = iso(v->origin);
      switch (v->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*v->geometry);
          vis.shape = RobotVisual::Shape::Box, vis.size_m = {b.dim.x, b.dim.y, b.dim.z};
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(*v->geometry);
          vis.shape = RobotVisual::Shape::Cylinder, vis.radius_m = c.radius, vis.length_m = c.length;
          break;
        }
        case urdf::Geometry::SPHERE:
          vis.shape = RobotVisual::Shape::Sphere, vis.radius_m = static_cast<const urdf::Sphere&>(*v->geometry).radius;
          break;
        case urdf::Geometry::MESH: {
          const auto& m = static_cast<const urdf::Mesh&>(*v->geometry);
          vis.shape = RobotVisual::Shape::Mesh, vis.filename = m.filename, vis.scale = {m.scale.x, m.scale.y, m.scale.z};
          break;
        }
        default: continue;
      }
      link.visuals.push_back(vis);
    }
    const int self = static_cast<int>(r.links.size());
    r.links.push_back(link);
    // Children in a geometric order, not urdfdom's (which sorts by joint name): moving
    // bodies before fixed frames, then the joint origin higher, then further left, then
    // further forward in the parent's frame. The same robot under other names is then
    // the same model, body for body (ties, at one origin, keep urdfdom's order).
    std::vector<urdf::LinkSharedPtr> children = l->child_links;
    const auto key = [](const urdf::LinkSharedPtr& c) {
      const auto& j = *c->parent_joint;
      const auto& p = j.parent_to_joint_origin_transform.position;
      return std::tuple(j.type == urdf::Joint::FIXED, -p.z, -p.y, -p.x);
    };
    std::stable_sort(children.begin(), children.end(), [&](const auto& a, const auto& b) { return key(a) < key(b); });
    for (auto c = children.rbegin(); c != children.rend(); ++c) pending.emplace_back(*c, self);
  }
  for (const auto& l : r.links) r.mass_kg += l.mass_kg;
  if (!(r.mass_kg > 0.0)) throw InputError(source, 0, 0, "has no mass (expected <inertial> elements)");
  const auto need = [&](const char* name) {
    const int i = r.find(name);
    if (i < 0)
      throw InputError(source, 0, 0, std::string("has no link '") + name +
                                         "' (expected the frames of models/robots/README.md: r_sole, l_sole, "
                                         "r_hand_contact, l_hand_contact, r_wrist_ft, l_wrist_ft, r_ankle_ft, l_ankle_ft)");
    return i;
  };
  r.r_sole = need("r_sole");
  r.l_sole = need("l_sole");
  r.r_hand = need("r_hand_contact");
  r.l_hand = need("l_hand_contact");
  r.r_wrist_ft = need("r_wrist_ft");
  r.l_wrist_ft = need("l_wrist_ft");
  r.r_ankle_ft = need("r_ankle_ft");
  r.l_ankle_ft = need("l_ankle_ft");
  const urdf::LinkConstSharedPtr sole = m->getLink("r_sole");
  const auto* box = sole->collision && sole->collision->geometry
                        ? dynamic_cast<const urdf::Box*>(sole->collision->geometry.get())
                        : nullptr;
  if (!box || !(box->dim.x > 0.0 && box->dim.y > 0.0))
    throw InputError(source, 0, 0, "link 'r_sole' has no <collision><box> giving the sole's length and width");
  r.sole_size_m = {box->dim.x, box->dim.y};
  if (!(r.mass_kg > 0.0 && r.mass_kg <= kMaxRobotMass_kg))
    throw InputError(source, 0, 0, "weighs " + std::to_string(r.mass_kg) + " kg (expected more than 0 and at most " +
                                       std::to_string(static_cast<int>(kMaxRobotMass_kg)) + " kg: the heaviest humanoids weigh 200-300)");
  return r;
}

RobotModel load_robot_urdf(const std::string& path) {
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxRobotDescriptionBytes)  // refused before it is read
    throw InputError(path, 0, 0, "is " + std::to_string(bytes) + " bytes (expected at most " +
                                     std::to_string(kMaxRobotDescriptionBytes) + ": a humanoid's URDF is 20-200 kB)");
  return parse_robot_urdf(read_text_file(path), path);
}

const RobotModel& builtin_robot() {
  static const RobotModel model = [] {
    RobotModel m = parse_robot_urdf(std::string(pivotal_hrp2_urdf, pivotal_hrp2_urdf_end), "hrp2-like");
    m.height_m = 1.54;  // Kaneko et al. 2004; the URDF's zero pose measures 1.540 m (models/robots/README.md)
    return m;
  }();
  return model;
}

const ImpliedTorque* largest_effort_ratio(const std::vector<ImpliedTorque>& torques) {
  const ImpliedTorque* worst = nullptr;
  for (const ImpliedTorque& t : torques)
    if (t.effort_Nm > 0.0 && (worst == nullptr || t.ratio() > worst->ratio())) worst = &t;
  return worst;
}

}  // namespace pivotal::models
