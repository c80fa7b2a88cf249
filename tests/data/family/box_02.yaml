# Pivotal test data, box family: box_02. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 3.000 kg, CoM (+0.020, -0.010, 0.280) m in the object frame
#   (origin at the centre of the bottom face; z = 0.40 of the 0.70 m height);
#   size 0.25 x 0.35 x 0.70 m, floor friction 0.60, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-22: `pivotal simulate`, the default controllers (balance on, the grip
#   the preflight derives: 31.9 N, 8.0 N needed per palm), CVODE 1e-4; the robot
#   stays up; object displacement (0.0886, -0.0117) m against the plan's (0.0906, -0.0119);
#   every check holds (before the hands carried their static share, control/pivot_task.h:
#   exit 1, the floor's friction at its cone for 0.45 s in step 1).
version: 1
name: family-box_02
object:
  size_m: [0.25, 0.35, 0.70]
  mass_kg: 3.0
  com_m: [0.020, -0.010, 0.280]
  pose: {x_m: 0.475, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.350 m (paper: 0.35 m); hands at x = 0.475 m
floor: {friction: 0.60}
grasp:
  height_m: 0.55               # 0.15 m below the top face
