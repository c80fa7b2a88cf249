# ctest -P script, the PaperSimulation fixture: `pivotal simulate paper` once per ctest run
# into DIR, with what it printed (out.txt, err.txt) and its exit code (exit_code.txt), for
# the tests that read the paper's simulation (testing::paper_simulation, tests/support.h).
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
execute_process(COMMAND ${PIVOTAL} simulate paper --out ${DIR}/run RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(WRITE ${DIR}/out.txt "${out}")
file(WRITE ${DIR}/err.txt "${err}")
file(WRITE ${DIR}/exit_code.txt "${rc}")
