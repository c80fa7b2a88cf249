# Pivotal test data, box family: box_02. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 3.000 kg, CoM (+0.020, -0.010, 0.280) m in the object frame
#   (origin at the centre of the bottom face; z = 0.40 of the 0.70 m height);
#   size 0.25 x 0.35 x 0.70 m, floor friction 0.60, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-15: `pivotal simulate` (commit b351847, tracking mode, CVODE 1e-4) completes
#   (exit 1), the robot does not fall; object displacement (0.0800, -0.0075) m
#   against the plan's (0.0906, -0.0119) m; floor normal force (fo_fz) 0.0 to
#   45.6 N over the pivot sequence; 2901 samples at 200 Hz; 7.0 s wall.
#   Exit 1: the pivot vertex drifts 33.5 mm in its step (limit 1 mm) and the floor
#   friction at the object saturates (mu f_n - |f_t| = 0), as on the paper scenario.
#   The hands lift the box off the floor (fo_fz = 0, up to 1.8 mm) for 391 samples
#   between t = 9.11 and 11.46 s (steps 4-6 carry it: the tracking-mode grip).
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
  impedance: {force_N: 25.0}   # the paper's, set: the bench's grip (without it the preflight derives one)
  # paper's 25 N grip: 2 x 1.0 x 0.7 x 25 N = 35 N >= the 29.4 N weight the hands may carry
# The family is the identification bench, simulated without the hand-force balance: with
# it every box of the family fails a check (README, "What the simulation shows").
control: {balance: false}
