# Pivotal test data, box family: box_01. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 2.000 kg, CoM (+0.000, +0.000, 0.300) m in the object frame
#   (origin at the centre of the bottom face; z = 0.50 of the 0.60 m height);
#   size 0.20 x 0.30 x 0.60 m, floor friction 0.80, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-22: `pivotal simulate`, the default controllers (balance on, the grip
#   the preflight derives: 25.0 N, 4.3 N needed per palm), CVODE 1e-4; the robot
#   stays up; object displacement (0.0764, -0.0106) m against the plan's (0.0776, -0.0102);
#   every check holds.
version: 1
name: family-box_01
object:
  size_m: [0.20, 0.30, 0.60]
  mass_kg: 2.0
  com_m: [0.000, 0.000, 0.300]
  pose: {x_m: 0.450, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.350 m (paper: 0.35 m); hands at x = 0.450 m
floor: {friction: 0.80}
grasp:
  height_m: 0.50               # 0.10 m below the top face
