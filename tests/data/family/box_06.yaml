# Pivotal test data, box family: box_06. A simulated box with known truth, for
# identification and margins tests (score the estimate against the truth below).
# TRUTH: mass 7.000 kg, CoM (+0.030, +0.000, 0.450) m in the object frame
#   (origin at the centre of the bottom face; z = 0.60 of the 0.75 m height);
#   size 0.20 x 0.45 x 0.75 m, floor friction 0.40, hand friction 1.0.
# Every key left out (the pivot sequence: Table 2; control; simulation) is the paper's.
# Checked 2026-12-15: `pivotal simulate` (commit b351847, tracking mode, CVODE 1e-4) completes
#   (exit 1), the robot does not fall; object displacement (0.1129, -0.0104) m
#   against the plan's (0.1165, -0.0153) m; floor normal force (fo_fz) 31.4 to
#   83.6 N over the pivot sequence; 2901 samples at 200 Hz; 10.6 s wall.
#   Exit 1: the pivot vertex drifts 10.3 mm in its step (limit 1 mm) and the floor
#   friction at the object saturates (mu f_n - |f_t| = 0), as on the paper scenario.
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
  # force_N raised from the paper's 25 N: in tracking mode the hands carry up to the
  # whole weight (steps 4-6), 68.7 N, against a friction capacity 2 mu f_n; the grip
  # dips to ~0.7 of its set value in the sequence, so f_n = 0.75 M g / mu, rounded up to 5 N
  # (2 x 1.0 x 0.7 x 55 N = 77 N >= 68.7 N).
  impedance: {force_N: 55.0}
# The family is the identification bench, simulated without the hand-force balance: with
# it every box of the family fails a check (README, "What the simulation shows").
control: {balance: false}
