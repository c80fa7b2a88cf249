# Pivotal test data, box family: box_03. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 4.000 kg, CoM (-0.030, +0.020, 0.360) m in the object frame
#   (origin at the centre of the bottom face; z = 0.45 of the 0.80 m height);
#   size 0.30 x 0.40 x 0.80 m, floor friction 1.00, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-22: `pivotal simulate`, the default controllers (balance on, the grip
#   the preflight derives: 31.4 N, 7.8 N needed per palm), CVODE 1e-4; the robot
#   stays up; object displacement (0.1004, -0.0130) m against the plan's (0.1035, -0.0136);
#   every check holds.
version: 1
name: family-box_03
object:
  size_m: [0.30, 0.40, 0.80]
  mass_kg: 4.0
  com_m: [-0.030, 0.020, 0.360]
  pose: {x_m: 0.480, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.330 m (paper: 0.35 m); hands at x = 0.480 m
floor: {friction: 1.00}
grasp:
  height_m: 0.60               # 0.20 m below the top face
