# Fuzz targets, one per boundary that hostile bytes cross (docs/testing.md, "Fuzzing"). One source each,
# built two ways: with MYOFEM_FUZZ=ON (clang) each links libFuzzer, and bench/fuzz.sh runs them
# for minutes; otherwise each links replay_main.cpp, and ctest replays its seed corpus
# (corpus/<target>) and every crash found so far (regressions/<target>, when there is one) -
# under ASan+UBSan in CI.
add_library(myofem_fuzz_support STATIC fuzz_input.cpp)
target_include_directories(myofem_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

function(myofem_fuzz_target name)
  add_executable(fuzz_${name} ${name}_fuzz.cpp)
  target_link_libraries(fuzz_${name} PRIVATE myofem_fuzz_support ${ARGN})
  if(MYOFEM_FUZZ)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(fuzz_${name} PRIVATE replay_main.cpp)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    add_test(NAME fuzz_replay.${name} COMMAND fuzz_${name} ${inputs})
  endif()
endfunction()

myofem_fuzz_target(emg_frame myofemd_service)
myofem_fuzz_target(command myofemd_service)
myofem_fuzz_target(emg_csv myofem_formats)
myofem_fuzz_target(emg_biosig myofem_formats)
myofem_fuzz_target(gmsh myofem_formats)
myofem_fuzz_target(tetgen myofem_formats)
myofem_fuzz_target(vtu myofem_formats)
myofem_fuzz_target(simulation_config myofem_setup)
myofem_fuzz_target(daemon_config myofem_setup)
myofem_fuzz_target(dashboard_admission myofem_dashboard)
