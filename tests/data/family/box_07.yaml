# Pivotal test data, box family: box_07. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 8.000 kg, CoM (+0.000, +0.020, 0.400) m in the object frame
#   (origin at the centre of the bottom face; z = 0.40 of the 1.00 m height);
#   size 0.30 x 0.35 x 1.00 m, floor friction 0.70, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-22: `pivotal simulate`, the default controllers (balance on, the grip
#   the preflight derives: 72.4 N, 18.1 N needed per palm), CVODE 1e-4; the robot
#   stays up; object displacement (0.0852, -0.0109) m against the plan's (0.0906, -0.0119);
#   every check holds.
version: 1
name: family-box_07
object:
  size_m: [0.30, 0.35, 1.00]
  mass_kg: 8.0
  com_m: [0.000, 0.020, 0.400]
  pose: {x_m: 0.490, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.340 m (paper: 0.35 m); hands at x = 0.490 m
floor: {friction: 0.70}
grasp:
  height_m: 0.62               # 0.38 m below the top face
