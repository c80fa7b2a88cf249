# The regression reference: the simulated paper run (`pivotal simulate paper`) as it was
# when this file was written, that every later version is validated against (ctest
# paper_regression). Made by scripts/make_reference_trace.py; regenerate it only when a
# change is meant to change the paper run, and say why in the commit.
#
# The tolerances come from the integrator's accuracy. The same run at
# simulation.accuracy 1e-5 instead of the paper's 1e-4 (2026-12-19) differs by at most:
# object CoM 9.2e-6 m (rms 4.4e-6), heading 4.4e-4 deg, robot CoM 3.7e-5 m, waist
# 5.3e-5 m, p_s 5.2e-5 m, soles 4e-8 m, grip 0.055 N (rms 0.0027 N). So the default run's
# integration error is below those; each tolerance is about 10 times them (20 for the
# largest errors, which sit on single contact events), which no change of the model, the
# contacts or a controller's gain stays under, while a different machine's rounding
# (1e-16, not amplified: the run is not chaotic at 1e-5) stays far below.
version: 1
kind: trace
name: paper-regression
trace: paper_reference_trace.csv
align: {signal: obj_com_dx, max_shift_s: 0.1}
signals:
  - {name: obj_com_dx, rmse: 5.0e-5, max_abs: 2.0e-4, final_abs: 5.0e-5, unit: m, why: "10x / 20x the accuracy-1e-5 difference (4.4e-6 rms, 9.2e-6 max)"}
  - {name: obj_com_dy, rmse: 5.0e-5, max_abs: 2.0e-4, final_abs: 5.0e-5, unit: m, why: "as obj_com_dx"}
  - {name: obj_yaw_deg, rmse: 5.0e-3, max_abs: 1.0e-2, final_abs: 5.0e-3, unit: deg, why: "20x the accuracy-1e-5 difference (4.4e-4 deg max)"}
  - {name: obj_z, rmse: 5.0e-5, max_abs: 2.0e-4, final_abs: 5.0e-5, unit: m, why: "as obj_com_dx"}
  - {name: com_x, rmse: 2.0e-4, max_abs: 8.0e-4, final_abs: 2.0e-4, unit: m, why: "10x / 20x the accuracy-1e-5 difference (1.5e-5 rms, 3.7e-5 max)"}
  - {name: com_y, rmse: 2.0e-4, max_abs: 8.0e-4, final_abs: 2.0e-4, unit: m, why: "as com_x"}
  - {name: com_z, rmse: 2.0e-4, max_abs: 8.0e-4, final_abs: 2.0e-4, unit: m, why: "as com_x"}
  - {name: waist_dx, rmse: 2.0e-4, max_abs: 1.0e-3, final_abs: 2.0e-4, unit: m, why: "10x / 20x the accuracy-1e-5 difference (2.2e-5 rms, 5.3e-5 max)"}
  - {name: lf_x, rmse: 1.0e-5, max_abs: 5.0e-5, final_abs: 1.0e-5, unit: m, why: "the soles stick: 4e-8 m at accuracy 1e-5; 1e-5 is any slip at all"}
  - {name: lf_y, rmse: 1.0e-5, max_abs: 5.0e-5, final_abs: 1.0e-5, unit: m, why: "as lf_x"}
  - {name: rf_x, rmse: 1.0e-5, max_abs: 5.0e-5, final_abs: 1.0e-5, unit: m, why: "as lf_x"}
  - {name: rf_y, rmse: 1.0e-5, max_abs: 5.0e-5, final_abs: 1.0e-5, unit: m, why: "as lf_x"}
  - {name: ps_x, rmse: 2.0e-4, max_abs: 1.0e-3, final_abs: 2.0e-4, unit: m, why: "20x the accuracy-1e-5 difference (1e-5 rms, 5.2e-5 max)"}
  - {name: ps_y, rmse: 2.0e-4, max_abs: 1.0e-3, final_abs: 2.0e-4, unit: m, why: "as ps_x"}
  - {name: grip_right_N, rmse: 0.05, max_abs: 1.0, final_abs: 0.05, unit: N, why: "20x the accuracy-1e-5 difference (0.0027 N rms, 0.055 N max, on a contact pad's switch)"}
  - {name: grip_left_N, rmse: 0.05, max_abs: 1.0, final_abs: 0.05, unit: N, why: "as grip_right_N"}
