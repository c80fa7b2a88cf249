# Pivotal test data, box family: box_08. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 3.500 kg, CoM (-0.010, -0.020, 0.230) m in the object frame
#   (origin at the centre of the bottom face; z = 0.35 of the 0.65 m height);
#   size 0.40 x 0.40 x 0.65 m, floor friction 0.45, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-22: `pivotal simulate`, the default controllers (balance on, the grip
#   the preflight derives: 39.1 N, 9.8 N needed per palm; both hands on eq. (1), which it derives
#   where one impedance hand would lean on the floor's friction), CVODE 1e-4; the robot
#   stays up; object displacement (0.1043, -0.0130) m against the plan's (0.1035, -0.0136);
#   exit 1: object does not slip on the floor; margins: floor friction at the object's contact.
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
