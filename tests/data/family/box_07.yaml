# Pivotal test data, box family: box_07. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 8.000 kg, CoM (+0.000, +0.020, 0.400) m in the object frame
#   (origin at the centre of the bottom face; z = 0.40 of the 1.00 m height);
#   size 0.30 x 0.35 x 1.00 m, floor friction 0.70, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-15: `pivotal simulate` (commit b351847, tracking mode, CVODE 1e-4) completes
#   (exit 0), the robot does not fall; object displacement (0.0871, -0.0117) m
#   against the plan's (0.0906, -0.0119) m; floor normal force (fo_fz) 49.8 to
#   88.8 N over the pivot sequence; 2901 samples at 200 Hz; 10.2 s wall.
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
  # force_N raised from the paper's 25 N: in tracking mode the hands carry up to the
  # whole weight (steps 4-6), 78.5 N, against a friction capacity 2 mu f_n; the grip
  # dips to ~0.7 of its set value in the sequence, so f_n = 0.75 M g / mu, rounded up to 5 N
  # (2 x 1.0 x 0.7 x 60 N = 84 N >= 78.5 N).
  impedance: {force_N: 60.0}
# The family is the identification bench, simulated without the hand-force balance: with
# it every box of the family fails a check (README, "What the simulation shows").
control: {balance: false}
