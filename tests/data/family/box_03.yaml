# Pivotal test data, box family: box_03. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 4.000 kg, CoM (-0.030, +0.020, 0.360) m in the object frame
#   (origin at the centre of the bottom face; z = 0.45 of the 0.80 m height);
#   size 0.30 x 0.40 x 0.80 m, floor friction 1.00, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-15: `pivotal simulate` (commit b351847, tracking mode, CVODE 1e-4) completes
#   (exit 0), the robot does not fall; object displacement (0.1013, -0.0126) m
#   against the plan's (0.1035, -0.0136) m; floor normal force (fo_fz) 17.4 to
#   44.7 N over the pivot sequence; 2901 samples at 200 Hz; 7.0 s wall.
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
  # force_N raised from the paper's 25 N: in tracking mode the hands carry up to the
  # whole weight (steps 4-6), 39.2 N, against a friction capacity 2 mu f_n; the grip
  # dips to ~0.7 of its set value in the sequence, so f_n = 0.75 M g / mu, rounded up to 5 N
  # (2 x 1.0 x 0.7 x 30 N = 42 N >= 39.2 N).
  impedance: {force_N: 30.0}
# The family is the identification bench, simulated without the hand-force balance: with
# it every box of the family fails a check (README, "What the simulation shows").
control: {balance: false}
