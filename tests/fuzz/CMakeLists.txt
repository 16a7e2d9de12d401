# The libFuzzer targets' corpora and crash inputs replayed as regression tests (docs/DESIGN.md
# 13): each fuzz/fuzz_<name>.cpp built with a small driver (replay_main.cpp) instead of
# libFuzzer, under the normal build, and run once on every file of fuzz/corpus/<name>/.
# Labels: fuzz_replay (all of them) and the executable's name.
set(FUZZ_REPLAY_svg superclothoid::fitting)
set(FUZZ_REPLAY_sketch_json superclothoid::fitting)
set(FUZZ_REPLAY_scene superclothoid::io)
set(FUZZ_REPLAY_curves superclothoid::geometry)
set(FUZZ_REPLAY_trajectory superclothoid::io)
set(FUZZ_REPLAY_simulate superclothoid::io)
set(FUZZ_REPLAY_render superclothoid::io)
foreach(name svg sketch_json scene curves trajectory simulate render)
  set(exe fuzz_replay_${name})
  add_executable(${exe} ${PROJECT_SOURCE_DIR}/fuzz/fuzz_${name}.cpp replay_main.cpp)
  target_link_libraries(${exe} PRIVATE ${FUZZ_REPLAY_${name}})
  superclothoid_warnings(${exe})
  superclothoid_test_optimization(${exe})
  add_test(NAME fuzz_replay.${name} COMMAND ${exe} ${PROJECT_SOURCE_DIR}/fuzz/corpus/${name})
  set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS "fuzz_replay;${exe}" TIMEOUT 120)
endforeach()

# What the fuzzers found, as named tests (each crash input is also in its corpus).
superclothoid_test(fuzz_findings_tests
  SOURCES findings_test.cpp
  LIBS superclothoid::io
  LABELS fuzz_replay)
