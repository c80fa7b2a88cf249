# Pivotal test data, box family: box_08. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 3.500 kg, CoM (-0.010, -0.020, 0.230) m in the object frame
#   (origin at the centre of the bottom face; z = 0.35 of the 0.65 m height);
#   size 0.40 x 0.40 x 0.65 m, floor friction 0.45, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-22: `pivotal simulate` refuses it (exit 1, nothing simulated): with both
#   hands on eq. (1), which the preflight derives where one impedance hand would lean on the
#   floor's friction (mu 0.45: 1.18 of it), the plan's statics use 0.67 of the floor's
#   friction and the landings up to 2.05 times that, 1.38 (analysis/preflight.h); it needs
#   mu 0.63 or more. Simulated before that check it slid 3.4 mm, the floor at its cone for 0.43 s as the
#   hands pushed it forward 10-18 N just as it landed. The identification tests run it on a
#   floor of 0.65 (family_test's scenario_of), where every check holds.
version: 1
name: family-box_08
object:
  size_m: [0.40, 0.40, 0.65]
  mass_kg: 3.5
  com_m: [-0.010, -0.020, 0.230]
  pose: {x_m: 0.490, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.290 m (paper: 0.35 m); hands at x = 0.490 m
floor: {friction: 0.45}
grasp:
  height_m: 0.55               # 0.10 m below the top face
