# Pivotal test data, box family: box_05. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 6.000 kg, CoM (-0.020, -0.030, 0.300) m in the object frame
#   (origin at the centre of the bottom face; z = 0.30 of the 1.00 m height);
#   size 0.40 x 0.30 x 1.00 m, floor friction 0.90, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-22: `pivotal simulate`, the default controllers (balance on, the grip
#   the preflight derives: 53.8 N, 13.5 N needed per palm), CVODE 1e-4; the robot
#   stays up; object displacement (0.0731, -0.0102) m against the plan's (0.0776, -0.0102);
#   every check holds.
version: 1
name: family-box_05
object:
  size_m: [0.40, 0.30, 1.00]
  mass_kg: 6.0
  com_m: [-0.020, -0.030, 0.300]
  pose: {x_m: 0.520, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.320 m (paper: 0.35 m); hands at x = 0.520 m
floor: {friction: 0.90}
grasp:
  height_m: 0.62               # 0.38 m below the top face
