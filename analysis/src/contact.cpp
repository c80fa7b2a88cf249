#include "pivotal/analysis/contact.h"

#include "pivotal/models/error.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

namespace pivotal::analysis {

std::string_view to_string(ContactMode m) {
  switch (m) {
    case ContactMode::Face: return "face";
    case ContactMode::Edge: return "edge";
    case ContactMode::Vertex: return "vertex";
    case ContactMode::Airborne: return "airborne";
    case ContactMode::Penetrating: return "penetrating";
  }
  return "?";
}

std::string ContactOptions::validate() const {
  if (!(touch_tolerance_m > 0.0 && std::isfinite(touch_tolerance_m))) return "the contact touch tolerance must be positive";
  if (!(penetration_limit_m > 0.0 && std::isfinite(penetration_limit_m)))
    return "the contact penetration limit must be positive";
  if (!(airborne_clearance_m > touch_tolerance_m && std::isfinite(airborne_clearance_m)))
    return "the airborne clearance must exceed the touch tolerance";
  if (!(min_dwell_s >= 0.0 && std::isfinite(min_dwell_s))) return "the contact minimum dwell must be 0 or positive";
  return {};
}

ContactState classify_contact(const models::BoxObject& box, const Eigen::Matrix3d& R_WO, const Eigen::Vector3d& p_WO,
                              const ContactOptions& options) {
  using models::Vertex;
  ContactState s;
  double z_min = std::numeric_limits<double>::infinity();
  double corner_min = z_min;  // the lowest of all eight corners
  const Eigen::Vector3d up_O(0.0, 0.0, box.size_m[2]);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p_OV_O = models::vertex_position_O(box, static_cast<Vertex>(i));
    const double z = (p_WO + R_WO * p_OV_O).z();
    const double z_top = (p_WO + R_WO * (p_OV_O + up_O)).z();
    s.height_m[static_cast<std::size_t>(i)] = z;
    z_min = std::min(z_min, z);
    corner_min = std::min({corner_min, z, z_top});
  }
  if (corner_min < -options.penetration_limit_m) {
    s.mode = ContactMode::Penetrating;
    return s;
  }
  if (z_min > options.airborne_clearance_m) {
    s.mode = ContactMode::Airborne;
    return s;
  }
  int touching = 0;
  double next = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < 4; ++i) {
    const double d = s.height_m[i] - z_min;
    if (d <= options.touch_tolerance_m) {
      s.touching[i] = true;
      ++touching;
    } else {
      next = std::min(next, d);
    }
  }
  s.lift_m = std::isfinite(next) ? next : 0.0;
  switch (touching) {
    case 1:
      s.mode = ContactMode::Vertex;
      for (int i = 0; i < 4; ++i)
        if (s.touching[static_cast<std::size_t>(i)]) s.vertex = i;
      break;
    case 2: {
      s.mode = ContactMode::Edge;
      int k = 0;
      for (int i = 0; i < 4; ++i)
        if (s.touching[static_cast<std::size_t>(i)]) s.edge[static_cast<std::size_t>(k++)] = i;
      // Vertex order NR, NL, FR, FL: the diagonals are (NR, FL) and (NL, FR).
      assert(!(s.edge[0] == 0 && s.edge[1] == 3) && !(s.edge[0] == 1 && s.edge[1] == 2));
      break;
    }
    default: s.mode = ContactMode::Face; break;
  }
  return s;
}

ContactSeries classify_contact_series(const models::BoxObject& box, const std::vector<double>& t_s,
                                      const std::vector<Eigen::Matrix3d>& R_WO, const std::vector<Eigen::Vector3d>& p_WO,
                                      const ContactOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) throw InputError("contact options", 0, 0, why);
  const std::size_t n = t_s.size();
  ContactSeries out;
  out.state.resize(n);
  out.stable.assign(n, true);
  for (std::size_t i = 0; i < n; ++i) out.state[i] = classify_contact(box, R_WO[i], p_WO[i], options);
  const auto same = [&](std::size_t a, std::size_t b) {
    return out.state[a].mode == out.state[b].mode && out.state[a].touching == out.state[b].touching;
  };
  // Runs of one mode and touching set: too short a run is not stable, and neither is the
  // half dwell at each end of a run that borders another.
  const double half = 0.5 * options.min_dwell_s;
  std::size_t a = 0;
  while (a < n) {
    std::size_t b = a;
    while (b + 1 < n && same(b + 1, a)) ++b;
    const bool short_run = t_s[b] - t_s[a] < options.min_dwell_s;
    for (std::size_t i = a; i <= b; ++i) {
      const bool near_start = a > 0 && t_s[i] - t_s[a] < half;
      const bool near_end = b + 1 < n && t_s[b] - t_s[i] < half;
      if (short_run || near_start || near_end) out.stable[i] = false;
    }
    a = b + 1;
  }
  return out;
}

}  // namespace pivotal::analysis
