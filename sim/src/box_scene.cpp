// The box alone on the floor: the contact model's acceptance scene.
#include <Simbody.h>

#include <Eigen/Geometry>

#include "contact_force.h"
#include "world.h"
#include "pivotal/models/constants.h"
#include "pivotal/models/error.h"
#include "pivotal/sim/simulation.h"
#include "simtk_eigen.h"
#include "stepper.h"

namespace pivotal::sim {

using namespace SimTK;


Rotation rotation(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return Rotation(Quaternion(q.w(), q.x(), q.y(), q.z()));
}

// A box body (object frame O at its bottom-face centre) with contact spheres at its
// eight corners, inset by their radius so that the corners themselves touch.
MassProperties box_mass_properties(const BoxObject& box) {
  const Vec3 half(box.size_m[0] / 2, box.size_m[1] / 2, box.size_m[2] / 2);
  const Vec3 com = simtk(box.p_OOcm_O);
  // Uniform-brick inertia about the CoM (the content's distribution is not described).
  const Inertia I_com = Inertia(UnitInertia::brick(half) * box.mass_kg);
  return MassProperties(box.mass_kg, com, I_com.shiftFromMassCenter(com, box.mass_kg));
}

void add_box_corners(ContactForce& contact, MobilizedBodyIndex box, const BoxObject& b, int material, int group) {
  for (int ix = -1; ix <= 1; ix += 2)
    for (int iy = -1; iy <= 1; iy += 2)
      for (int iz = 0; iz <= 1; ++iz) {
        FloorPoint p;
        p.body = box;
        p.station_B = simtk(models::corner_centre_O(b, ix, iy, iz == 1));
        p.radius = b.corner_radius_m;
        p.material = material;
        p.group = group;
        contact.add_floor_point(p);
      }
}

std::string BoxSceneOptions::validate() const {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(box.mass_kg) || !(box.size_m.minCoeff() > 0.0)) return "the box needs a positive mass and size";
  if (!positive(duration_s) || !positive(accuracy) || !positive(control_period_s))
    return "the duration, the accuracy and the control period must be positive";
  return {};
}

std::vector<BoxSceneSample> simulate_box(const BoxSceneOptions& o) {
  if (const std::string why = o.validate(); !why.empty()) throw InputError("box scene options", 0, 0, why);
  MultibodySystem system;
  SimbodyMatterSubsystem matter(system);
  GeneralForceSubsystem forces(system);
  Force::Gravity gravity(forces, matter, -ZAxis, kStandardGravity_mps2);
  const Body::Rigid body(box_mass_properties(o.box));
  MobilizedBody::Free box(matter.Ground(), Transform(), body, Transform());
  auto* contact = new ContactForce(matter, {o.material});
  add_box_corners(*contact, box.getMobilizedBodyIndex(), o.box, 0, 0);
  Force::Custom contact_force(forces, contact);
  Force::ConstantForce push(forces, box, simtk(o.push_point_O), simtk(o.push_N));
  system.realizeTopology();
  State s = system.getDefaultState();
  box.setQToFitTransform(s, Transform(rotation(o.R_WO), simtk(o.p_WO)));
  // The push is switched on at push_start_s: a disabled force until then.
  push.disable(s);
  std::vector<BoxSceneSample> out;
  StepperOptions so;
  so.kind = o.integrator;
  so.accuracy = o.accuracy;
  so.period_s = o.control_period_s;
  so.end_s = o.duration_s;
  run(
      system, s, so,
      [&](State& st) {
        contact->update_anchors(st);
        const bool on = o.push_N.norm() > 0.0 && st.getTime() >= o.push_start_s - 1e-12;
        const bool was_on = !push.isDisabled(st);
        if (on) push.enable(st); else push.disable(st);
        return on != was_on;  // switching the push on is a discontinuity
      },
      [&](const State& st) {
        system.realize(st, Stage::Velocity);
        BoxSceneSample smp;
        smp.t_s = st.getTime();
        const Transform& X = box.getBodyTransform(st);
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) smp.R_WO(i, j) = X.R()[i][j];
        smp.p_WO = eig(X.p());
        smp.v_WO = eig(box.findStationVelocityInGround(st, Vec3(0)));
        Vec3 f(0);
        for (const auto& r : contact->read_floor(st)) f += r.force_G;
        smp.floor_force_W = eig(f);
        out.push_back(smp);
      });
  return out;
}

}  // namespace pivotal::sim
