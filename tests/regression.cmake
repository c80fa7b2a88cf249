# ctest paper_regression: the paper run of this build against the checked-in reference
# (tests/data/paper_regression.yaml, its tolerances argued there from the integrator's
# accuracy). -DPIVOTAL=<the program> -DREFERENCE=<the yaml> -DWORK=<a scratch folder>
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${PIVOTAL} simulate paper --out ${WORK}/sim RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pivotal simulate paper exited ${rc}:\n${err}")
endif()
execute_process(COMMAND ${PIVOTAL} validate ${WORK}/sim/trace.csv --reference ${REFERENCE} --out ${WORK}/validate
                RESULT_VARIABLE rc ERROR_VARIABLE err)
message("${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the paper run no longer matches the reference (exit ${rc}; ${WORK}/validate/report.html shows where): "
                      "if the change is meant to change the run, regenerate tests/data/paper_reference_trace.csv "
                      "(scripts/make_reference_trace.py) and say why")
endif()
