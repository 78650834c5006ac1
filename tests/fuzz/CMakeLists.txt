# Fuzz harnesses (README "Hardening"): one file per reader of untrusted input, each defining
# LLVMFuzzerTestOneInput (fuzz_target.h). In every build, mcb_fuzz_replay_<name> runs the
# committed inputs through the same entry point: ctest fuzz_regressions_<name> replays
# regressions/<name>/ (every input that ever failed) and corpus/<name>/ (the seeds). With
# -DMCB_FUZZ=ON (clang) fuzz_<name> is the libFuzzer binary scripts/fuzz.sh runs.
set(MCB_FUZZ_HARNESSES spec_planning rail_csv planar_csv beacon_map map_yaml_pgm models_file
                       result_reader http_router)
foreach(h IN LISTS MCB_FUZZ_HARNESSES)
  set(libs mcb::engine nlohmann_json::nlohmann_json)
  if(h STREQUAL "http_router")
    set(libs mcb_server)
  endif()
  set(targets mcb_fuzz_replay_${h})
  add_executable(mcb_fuzz_replay_${h} fuzz_${h}.cpp replay_main.cpp)
  if(MCB_FUZZ)
    add_executable(fuzz_${h} fuzz_${h}.cpp)
    target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${h} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
    list(APPEND targets fuzz_${h})
  endif()
  foreach(t IN LISTS targets)
    target_link_libraries(${t} PRIVATE ${libs})
    target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/engine/src
                                            ${PROJECT_SOURCE_DIR}/server)
    mcb_warnings(${t})
  endforeach()
  set(replay_dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${h})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${h})
    list(PREPEND replay_dirs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${h})
  endif()
  add_test(NAME fuzz_regressions_${h} COMMAND mcb_fuzz_replay_${h} ${replay_dirs})
  set_tests_properties(fuzz_regressions_${h} PROPERTIES LABELS unit)
endforeach()
