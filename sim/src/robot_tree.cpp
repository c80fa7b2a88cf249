#include "robot_tree.h"

#include <cmath>
#include <stdexcept>

#include "simtk_eigen.h"

namespace pivotal::sim {

using namespace SimTK;

RobotTree::RobotTree(const World& w) {
  if (w.servo == nullptr || !w.base.isValid()) throw std::invalid_argument("RobotTree: the World has no robot");
  const SimbodyMatterSubsystem& matter = w.matter;
  link_of_body_.assign(static_cast<std::size_t>(matter.getNumBodies()), -1);
  std::vector<int> joint_of_body(static_cast<std::size_t>(matter.getNumBodies()), -1);
  for (std::size_t j = 0; j < w.servo->joints().size(); ++j) joint_of_body[w.servo->joints()[j].body] = static_cast<int>(j);
  // Simbody numbers its bodies parents first.
  for (MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    if (w.box.isValid() && b == w.box) continue;
    const MobilizedBody& mb = matter.getMobilizedBody(b);
    Link l;
    l.body = b;
    const MassProperties& mp = mb.getDefaultMassProperties();
    l.mass_kg = mp.getMass();
    l.com_B = eig(mp.getMassCenter());
    l.I_com_B = eig(mp.calcCentralInertia().toMat33());
    if (b == w.base) {
      if (!links_.empty()) throw std::invalid_argument("RobotTree: the robot's base is not its first body");
      if (!MobilizedBody::Free::isInstanceOf(mb) || !(mb.getDefaultInboardFrame().p() == Vec3(0)) ||
          !(mb.getDefaultOutboardFrame().p() == Vec3(0)) ||
          !(mb.getDefaultInboardFrame().R().asMat33() == Mat33(1)) || !(mb.getDefaultOutboardFrame().R().asMat33() == Mat33(1)))
        throw std::invalid_argument("RobotTree: the base is not a Free body on ground-aligned frames");
    } else {
      l.parent = link_of_body_[mb.getParentMobilizedBody().getMobilizedBodyIndex()];
      l.joint = joint_of_body[b];
      if (l.parent < 0 || l.joint < 0 || !MobilizedBody::Pin::isInstanceOf(mb))
        throw std::invalid_argument("RobotTree: not a tree of servoed pins on the base");
      const Transform& X_PF = mb.getDefaultInboardFrame();
      const Transform X_MB = ~mb.getDefaultOutboardFrame();
      l.R_PF = eig(X_PF.R().asMat33());
      l.p_PF = eig(X_PF.p());
      l.R_MB = eig(X_MB.R().asMat33());
      l.p_MB = eig(X_MB.p());
    }
    link_of_body_[b] = static_cast<int>(links_.size());
    links_.push_back(l);
    mass_kg_ += l.mass_kg;
  }
}

void RobotTree::pin(const Link& l, const Eigen::Matrix3d& R_P, const Eigen::Vector3d& p_P, double q, Pose& out) {
  const Eigen::Matrix3d R_F = R_P * l.R_PF;
  out.joint = p_P + R_P * l.p_PF;
  const double c = std::cos(q), s = std::sin(q);
  Eigen::Matrix3d R_M;  // R_F Rz(q)
  R_M.col(0) = c * R_F.col(0) + s * R_F.col(1);
  R_M.col(1) = -s * R_F.col(0) + c * R_F.col(1);
  R_M.col(2) = R_F.col(2);
  out.axis = R_F.col(2);
  out.R = R_M * l.R_MB;
  out.p = out.joint + R_M * l.p_MB;
}

void RobotTree::forward(const Eigen::Matrix3d& R0, const Eigen::Vector3d& p0, const double* q, std::vector<Pose>& out) const {
  out.resize(links_.size());
  out[0].R = R0;
  out[0].p = out[0].joint = p0;
  out[0].axis.setZero();
  for (std::size_t i = 1; i < links_.size(); ++i) {
    const Link& l = links_[i];
    const Pose& P = out[static_cast<std::size_t>(l.parent)];
    pin(l, P.R, P.p, q[l.joint], out[i]);
  }
}

}  // namespace pivotal::sim
