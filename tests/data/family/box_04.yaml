# Pivotal test data, box family: box_04. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 5.000 kg, CoM (+0.010, +0.030, 0.540) m in the object frame
#   (origin at the centre of the bottom face; z = 0.60 of the 0.90 m height);
#   size 0.35 x 0.45 x 0.90 m, floor friction 0.50, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-15: `pivotal simulate` (commit b351847, tracking mode, CVODE 1e-4) completes
#   (exit 1), the robot does not fall; object displacement (0.1135, -0.0138) m
#   against the plan's (0.1165, -0.0153) m; floor normal force (fo_fz) 18.2 to
#   65.1 N over the pivot sequence; 2901 samples at 200 Hz; 10.1 s wall.
#   Exit 1: the pivot vertex drifts 4.9 mm in its step (limit 1 mm) and the floor
#   friction at the object saturates (mu f_n - |f_t| = 0), as on the paper scenario.
version: 1
name: family-box_04
object:
  size_m: [0.35, 0.45, 0.90]
  mass_kg: 5.0
  com_m: [0.010, 0.030, 0.540]
  pose: {x_m: 0.500, y_m: 0.0, yaw_deg: 0.0}   # near face at x = 0.325 m (paper: 0.35 m); hands at x = 0.500 m
floor: {friction: 0.50}
grasp:
  height_m: 0.62               # 0.28 m below the top face
  # force_N raised from the paper's 25 N: in tracking mode the hands carry up to the
  # whole weight (steps 4-6), 49.1 N, against a friction capacity 2 mu f_n; the grip
  # dips to ~0.7 of its set value in the sequence, so f_n = 0.75 M g / mu, rounded up to 5 N
  # (2 x 1.0 x 0.7 x 40 N = 56 N >= 49.1 N).
  impedance: {force_N: 40.0}
# The family is the identification bench, simulated without the hand-force balance: with
# it every box of the family fails a check (README, "What the simulation shows").
control: {balance: false}
