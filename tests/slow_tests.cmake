# ctest include file (tests/CMakeLists.txt adds it after the suites' discovery files): the
# discovered tests that take more than 5 s on the project's 2-core machine get the label
# `slow` beside their suite's `sim` (measured 2026-12-21, Release, ctest -j2).
# report_browser is labelled where it is added.
set_tests_properties(
  PivotTask.BalancingPointIsTheSimulatedCentreOfPressure       # 9.9 s: two paper runs (Simbody, CVODE)
  PivotTask.SimbodyAndCvodeAgree                               # 9.9 s: the same fixture
  PivotTask.ARenamedHumanoidWithItsOwnProfileRunsTheSameTask  # 9.0 s: a paper run on a renamed URDF
  OutputSet.SimulateKilledInItsCommitOrInterruptedKeepsOneSet # 9.5 s: a dozen simulate runs killed
  CliSimulate.TwoCyclesWalkTheBoxWithTheHandsOnIt             # 5.0 s: two cycles with stepping
  MarginsCli.ALongLogIsStreamedAndItsReportBounded             # 5.3 s: margins of 40 k and 200 k rows
  IkLoop.TheIterationMapPredictsTheFlip                        # 23 s: four chattering runs, the IK's map every 10 ticks
  PROPERTIES LABELS "sim;slow" COST 10)  # COST: started early by ctest -j on a fresh build
