# The paper's figures (Yoshida et al. 2006, "Pivoting a large object: whole-body
# manipulation by a humanoid robot") as a reference that `pivotal run` validates the
# simulated paper scenario against (`pivotal validate TRACE --reference paper-figures`).
# Each figure: what the paper reports, the statistic of the trace that measures it, a
# tolerance and why. Our robot is an HRP-2-class model, not HRP-2, and our floor and
# hands are compliant with friction, where the paper's simulator (OpenHRP) had its own
# contact model; a tolerance is the distance at which a difference says the physics or
# the controller differs, not the noise of one run. A figure's `id` is how the reports
# quote it (models::paper_figure): this file is the one home of the paper's figures.
version: 1
kind: figures
name: paper-figures
figures:
  - id: displacement_x_simulated
    name: "object displacement x, simulated (Fig. 8)"
    signal: obj_com_dx
    statistic: final
    expected: 0.073
    tolerance: 0.024
    unit: m
    source: "Fig. 8 and text: 'the object is displaced by 0.073 m in the x direction' (OpenHRP)"
    why: >-
      the rigid, slip-free plan gives 0.0906 m, 17.6 mm above the paper's simulation: the
      hands' compliance and slip on the faces and the vertex's drift take that much off
      the rigid figure, by amounts each contact model sets for itself. A firm pivot lands
      within the drift the slip check allows of the plan, 1 mm a step over the six steps,
      either way: so a simulation within 17.6 + 6 = 24 mm of 0.073 m is one the checks
      call a firm pivot (0.0932 m, measured 2026-12-22, the hands where the plan puts
      them); beyond it the grip or the floor contact differs from a firm pivot.
  - id: displacement_x_hardware
    name: "object displacement x, against HRP-2 (text)"
    signal: obj_com_dx
    statistic: final
    expected: 0.06
    tolerance: 0.039
    unit: m
    source: "experiments: 'the displacement in the x direction was around 0.06 m as expected from simulation'"
    why: >-
      'around 0.06 m' on hardware, 13 mm below the paper's own simulation, so the
      hardware figure is no closer to a simulation than that 13 mm plus the 24 mm allowed
      against the paper's simulation (and 2 mm for 'around').
  - name: "object displacement x reduces first (Fig. 8)"
    signal: obj_com_dx
    statistic: min
    window_s: [sequence_start, sequence_start+1.0]
    at_most: 0.0
    unit: m
    source: "Fig. 8: 'the displacement x reduces first and then increases' (the first incline, 1 s)"
    why: "inclining about the near vertex moves the CoM back: any decrease at all reproduces the figure's shape"
  - name: "grip force settled, impedance hand (Fig. 9)"
    signal: grip_right_N
    statistic: mean
    window_s: [sequence_start-0.5, sequence_start]
    expected: 25.0
    tolerance: 2.5
    unit: N
    source: "Fig. 9: the contact forces 'stabilise around f_d = 25 N' before the manipulation"
    why: >-
      eq. (1) drives the impedance hand's filtered wrist force to f_d; 10 % is the
      paper's 'around' and covers the 20-sample filter's lag on a settling force.
  - name: "grip force settled, position hand (Fig. 9)"
    signal: grip_left_N
    statistic: mean
    window_s: [sequence_start-0.5, sequence_start]
    expected: 25.0
    tolerance: 5.0
    unit: N
    source: "Fig. 9: both contact forces stabilise around f_d"
    why: >-
      the position hand holds its closing depth, so its force follows the impedance
      hand's through the box only as far as the box and the soles are stiff; 20 %.
  - name: "grip force holds during the sequence (Fig. 9)"
    signal: grip_right_N
    statistic: min
    window_s: [sequence_start, sequence_end]
    at_least: 5.0
    unit: N
    source: "Fig. 9: the forces decrease during the manipulation but the object is held"
    why: "the 3 kg box needs mu f_n >= its half weight per hand at most, 14.7 N at mu 1; 5 N is a grip that is about to let go"
  - id: waist_shift_x
    name: "waist shift along x (Fig. 10)"
    signal: waist_dx
    statistic: extreme_change
    window_s: [sequence_start, sequence_end]
    expected: -0.015
    tolerance: 0.03
    unit: m
    source: "Fig. 10: the waist moves 'so that [p_s] coincides with the centre of the feet (shift along x axis of 0.015 m)'"
    why: >-
      the shift is what balances the hand forces' moment with the robot's weight, so it
      scales with the arms' reach and the mass above the waist: an HRP-2-class model's
      masses and arm posture are not HRP-2's. Within 30 mm the balance control does the
      paper's job; the sign (backwards, away from the box) is the figure's.
  - name: "Table 2 timing: the pivot sequence lasts 10 s"
    statistic: phase_duration
    phase: sequence
    expected: 10.0
    tolerance: 0.02
    unit: s
    source: "Table 2: six steps of 1, 3, 1, 1, 3, 1 s"
    why: "the phase switches at control ticks (5 ms): two ticks per boundary pair at most"
