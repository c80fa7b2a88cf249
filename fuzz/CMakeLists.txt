# libFuzzer harnesses (issue 14): the scenario loader, the trace reader and the URDF
# loader, each fed arbitrary bytes. Built only in their own configuration, with Debian's
# clang (-DPIVOTAL_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++: scripts/fuzz.sh), where every
# target of pivotal::models carries ASan, UBSan and libFuzzer's coverage.
foreach(target scenario trace urdf)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE pivotal::models)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  pivotal_warnings(fuzz_${target})
endforeach()
