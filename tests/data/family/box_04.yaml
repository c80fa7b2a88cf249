# Pivotal test data, box family: box_04. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 5.000 kg, CoM (+0.010, +0.030, 0.540) m in the object frame
#   (origin at the centre of the bottom face; z = 0.60 of the 0.90 m height);
#   size 0.35 x 0.45 x 0.90 m, floor friction 0.50, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-22: `pivotal simulate` refuses it (exit 1, nothing simulated): with both
#   hands on eq. (1), which the preflight derives where one impedance hand would lean on the
#   floor's friction, the plan's statics use 0.53 of the floor's friction and the landings
#   up to 2.05 times that (analysis/preflight.h); it needs mu 0.54 or more. Simulated before that check,
#   every check held, the floor at 0.94 of its cone at a landing. The identification tests
#   run it on a floor of 0.55 (family_test's scenario_of).
version: 1
name: family-box_04
object:
  size_m: [0.35, 0.45, 0.90]
  mass_kg: 5.0
  com_m: [0.010, 0.030, 0.540]
  pose: {x_m: 0.500, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.325 m (paper: 0.35 m); hands at x = 0.500 m
floor: {friction: 0.50}
grasp:
  height_m: 0.62               # 0.28 m below the top face
