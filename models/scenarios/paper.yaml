# The built-in paper scenario: Yoshida et al. 2006, "Pivoting a large object:
# whole-body manipulation by a humanoid robot", section "Simulation" and Table 2.
# Selected by the name `paper`; every key a user's scenario leaves out takes its
# value from here.
version: 1
name: paper
robot:
  model: hrp2-like            # HRP-2: 30 DoF, 58 kg, 1.54 m (paper, "Simulation")
object:
  shape: box
  size_m: [0.20, 0.35, 1.20]  # depth 0.2 m, width 0.35 m, height 1.2 m
  mass_kg: 3.0
  com_m: [0.0, 0.0, 0.60]     # not stated in the paper: taken at the geometric centre
  pose: {x_m: 0.45, y_m: 0.0, yaw_deg: 0.0}
floor: {friction: 0.8}
grasp:
  height_m: 0.62              # "The z position of contact point is set at 0.62 m"
  impedance: {hand: right, mass_kg: 10.0, damping_Ns_per_m: 300.0, force_N: 25.0,
              both_hands: false}  # true: both hands on eq. (1) (not the paper's: one hand)
  friction: 1.0
pivot:
  steps:                      # Table 2; the axes a1 = (3, -1, 0), a2 = (3, 1, 0)
    - {type: incline,      vertex: near-right, axis: [3, -1, 0], angle_deg:   5, duration_s: 1}
    - {type: rotate,       vertex: near-right,                   angle_deg: -15, duration_s: 3}
    - {type: incline_back, vertex: near-right,                   angle_deg:  -5, duration_s: 1}
    - {type: incline,      vertex: near-left,  axis: [3,  1, 0], angle_deg:  -5, duration_s: 1}
    - {type: rotate,       vertex: near-left,                    angle_deg:  15, duration_s: 3}
    - {type: incline_back, vertex: near-left,                    angle_deg:   5, duration_s: 1}
  cycles: 1                   # the cycles times the steps' durations: at most 600 s
  step_threshold_m: 0.05      # D = 50 mm
  stepping: false             # true: the robot steps by D where the plan says (Fig. 11; cycles > 1 need it). The
                              # paper's Figs. 7-10 are the manipulation alone, its Fig. 11 a separate stepping run
control:
  period_s: 0.005             # force sensors sampled every 5 ms (0.0001 to 0.1 s)
  force_filter_samples: 20    # "an average value of the last 20 samplings"
  balance: true
simulation:
  settle_s: 1.0               # at most 60 s
  accuracy: 1.0e-4
  integrator: cvode           # cvode (SUNDIALS BDF) | cpodes (Simbody BDF) | rk-merson, rk3, semi-explicit-euler2 (explicit) | dopri5 (high-gain only)
  plant: torque-servo         # torque-servo (joints driven by their servos' torques) | high-gain (joints follow their
                              # references exactly: prescribed motion; integrator dopri5 unless set, never cvode)
  max_steps_per_period: 20000 # more internal steps in one 5 ms control period: numerical failure (exit 3)
  contact:                    # Hunt-Crossley normal + bristle friction; models/contact.md argues each
    sole_floor: {stiffness_N_per_m1_5: 2.0e6, dissipation_s_per_m: 1.0,
                 tangential_stiffness_N_per_m: 2.0e5, tangential_damping_Ns_per_m: 1500.0}
    box_floor:  {stiffness_N_per_m1_5: 1.0e6, dissipation_s_per_m: 1.0,
                 tangential_stiffness_N_per_m: 1.0e5, tangential_damping_Ns_per_m: 300.0}
    hand_box:   {stiffness_N_per_m1_5: 3.0e4, dissipation_s_per_m: 2.0,
                 tangential_stiffness_N_per_m: 1.0e4, tangential_damping_Ns_per_m: 50.0}
  sensor_noise: {wrist_force_N: 0.0, seed: 1}
