#include "tree_contacts.h"

#include <stdexcept>
#include <string>

namespace pivotal::sim {

using namespace SimTK;

TreeBox::TreeBox(const World& w, const RobotTree& tree, const char* who) {
  for (const FloorPoint& p : w.contact->floor_points())
    if (tree.link_of(p.body) < 0 && !(w.box.isValid() && p.body == w.box))
      throw std::invalid_argument(std::string(who) + ": a floor contact on neither the robot nor the box");
  for (const BoxPoint& p : w.contact->box_points())
    if (tree.link_of(p.body) < 0) throw std::invalid_argument(std::string(who) + ": a hand contact not on the robot");
  if (!w.box.isValid()) return;
  present = true;
  const MassProperties& mp = w.matter.getMobilizedBody(w.box).getDefaultMassProperties();
  mass_kg = mp.getMass();
  com_O = eig(mp.getMassCenter());
  I_com_O = eig(mp.calcCentralInertia().toMat33());
  size_m = eig(w.contact->box_size());
}

}  // namespace pivotal::sim
