// How the object touches the floor, from its pose and geometry alone: which of the
// bottom vertices are on the floor decides face, edge or single-vertex contact. The
// statics (eqs. 2-3) and the identification use only samples whose mode they fit.
//
// A real floor is compliant and a logged pose is noisy, so contact is decided from the
// vertices' heights RELATIVE to the lowest one, not from their heights above z = 0: a
// loaded corner sinks into a compliant floor (Hunt-Crossley, (F/k)^(2/3): 1.9 mm at 80 N
// on the default 1e6 N/m^1.5 floor, plus a rounded corner's 0.2 mm), and a motion-capture
// floor plane is good to a few millimetres. Absolute heights decide only what no floor
// does: centimetres below it (penetration: a wrong floor height or the wrong columns)
// or clear above it (airborne).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string_view>
#include <vector>

#include "pivotal/models/scenario.h"

namespace pivotal::analysis {

enum class ContactMode { Face, Edge, Vertex, Airborne, Penetrating };
std::string_view to_string(ContactMode m);

struct ContactOptions {
  // A bottom vertex touches when it is within this height of the lowest one. 3 mm: above
  // the sink difference of two loaded corners on a compliant floor (< 2 mm at 80 N on the
  // default floor) plus the relative-height noise of a smoothed motion-capture pose
  // (0.5 deg on a 0.2 m edge is 1.7 mm raw, ~0.5 mm after the 0.15 s smoothing), and
  // below what a pivot lifts the others (the paper's 5 deg incline lifts the nearest
  // other vertex of a 0.2 m deep box by 5.5 mm, the far ones by centimetres). A vertex
  // lifted less than this is taken as touching: an edge where the truth is a vertex
  // loses two moment rows, never makes a wrong one.
  double touch_tolerance_m = 3e-3;
  // The lowest vertex more than this below z = 0 is penetration: no floor sinks 2 cm.
  double penetration_limit_m = 0.02;
  // The lowest vertex more than this above z = 0 is airborne (lifted by the hands).
  // Below it a lifted object is still classified by its lowest vertex, which is harmless:
  // with no floor force the moment balance holds about any point.
  double airborne_clearance_m = 0.02;
  // Time series: a mode must last this long to count (shorter runs, and the first and
  // last of this span at each change, are "transition", used by nothing): the contact
  // cannot flicker with noise, and the smoothing differentiator's window (0.15 s half
  // width) is not split across an impact.
  double min_dwell_s = 0.05;
  /// Empty when valid, else what is wrong.
  std::string validate() const;
};

struct ContactState {
  ContactMode mode = ContactMode::Airborne;
  std::array<bool, 4> touching{};       // per bottom vertex, in models::Vertex order
  std::array<double, 4> height_m{};     // bottom vertex heights, world z
  int vertex = -1;                      // the single vertex (mode Vertex), else -1
  std::array<int, 2> edge{-1, -1};      // the two vertices of the edge (mode Edge)
  double lift_m = 0.0;                  // how far the next vertex is above the touching ones
};

/// Classifies the contact of a box at pose (R_WO, p_WO). One touching vertex is Vertex
/// contact, two an Edge, three or four a Face (the bottom face is planar). Two touching
/// vertices are always adjacent: for a rectangle the heights of a diagonal pair sum to
/// those of the other pair, so a diagonal within the tolerance of the lowest puts the
/// other two within it too.
ContactState classify_contact(const models::BoxObject& box, const Eigen::Matrix3d& R_WO, const Eigen::Vector3d& p_WO,
                              const ContactOptions& options = {});

/// Per-sample contact over a time series, with the minimum dwell applied: `stable[i]` is
/// false for samples in a run shorter than min_dwell_s and within min_dwell_s / 2 of a
/// change of mode or of the touching vertex set.
struct ContactSeries {
  std::vector<ContactState> state;
  std::vector<bool> stable;
};
ContactSeries classify_contact_series(const models::BoxObject& box, const std::vector<double>& t_s,
                                      const std::vector<Eigen::Matrix3d>& R_WO, const std::vector<Eigen::Vector3d>& p_WO,
                                      const ContactOptions& options = {});

}  // namespace pivotal::analysis
