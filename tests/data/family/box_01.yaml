# Pivotal test data, box family: box_01. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 2.000 kg, CoM (+0.000, +0.000, 0.300) m in the object frame
#   (origin at the centre of the bottom face; z = 0.50 of the 0.60 m height);
#   size 0.20 x 0.30 x 0.60 m, floor friction 0.80, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-15: `pivotal simulate` (commit b351847, tracking mode, CVODE 1e-4) completes
#   (exit 1), the robot does not fall; object displacement (0.0735, -0.0077) m
#   against the plan's (0.0776, -0.0102) m; floor normal force (fo_fz) 0.0 to
#   27.0 N over the pivot sequence; 2901 samples at 200 Hz; 10.8 s wall.
#   Exit 1: the pivot vertex drifts 23.5 mm in its step (limit 1 mm) and the floor
#   friction at the object saturates (mu f_n - |f_t| = 0), as on the paper scenario.
#   The hands lift the box off the floor (fo_fz = 0, up to 3.2 mm) for 490 samples
#   between t = 9.02 and 11.46 s (steps 4-6 carry it: the tracking-mode grip).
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
  impedance: {force_N: 25.0}   # the paper's, set: the bench's grip (without it the preflight derives one)
  # paper's 25 N grip: 2 x 1.0 x 0.7 x 25 N = 35 N >= the 19.6 N weight the hands may carry
# The family is the identification bench, simulated without the hand-force balance: with
# it every box of the family fails a check (README, "What the simulation shows").
control: {balance: false}
