# Pivotal test data, box family: box_06. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 7.000 kg, CoM (+0.030, +0.000, 0.450) m in the object frame
#   (origin at the centre of the bottom face; z = 0.60 of the 0.75 m height);
#   size 0.20 x 0.45 x 0.75 m, floor friction 0.40, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-22: `pivotal simulate`, the default controllers (balance on, the grip
#   the preflight derives: 76.1 N, 19.0 N needed per palm; both hands on eq. (1), which it derives
#   where one impedance hand would lean on the floor's friction), CVODE 1e-4; the robot
#   stays up; object displacement (0.1126, -0.0137) m against the plan's (0.1165, -0.0153);
#   every check holds.
version: 1
name: family-box_06
object:
  size_m: [0.20, 0.45, 0.75]
  mass_kg: 7.0
  com_m: [0.030, 0.000, 0.450]
  pose: {x_m: 0.450, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.350 m (paper: 0.35 m); hands at x = 0.450 m
floor: {friction: 0.40}
grasp:
  height_m: 0.58               # 0.17 m below the top face
