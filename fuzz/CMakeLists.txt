# libFuzzer harnesses (docs/faults.md, "Bad input"): one program per input format. Configured by scripts/fuzz.sh
# with clang and -DOMS_BUILD_FUZZ=ON. The harnesses link the parsers and what they need, not the whole library:
# instrumented for coverage and the sanitizers, the whole library takes an hour to build on two cores.
set(OMS_FUZZ_TARGETS action_language object_yaml scenario_yaml oms_log mit_push estimate_store)
file(GLOB OMS_FUZZ_LIBRARY_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/geometry/*.cc ${PROJECT_SOURCE_DIR}/src/mechanics/*.cc ${PROJECT_SOURCE_DIR}/src/models/*.cc
  ${PROJECT_SOURCE_DIR}/src/viewer/*.cc)
list(APPEND OMS_FUZZ_LIBRARY_SOURCES
  ${PROJECT_SOURCE_DIR}/src/frontend/action_language.cc
  ${PROJECT_SOURCE_DIR}/src/knowledge/estimate_store.cc
  ${PROJECT_SOURCE_DIR}/src/prediction/mit_push_file.cc
  ${PROJECT_SOURCE_DIR}/src/sim/scenario.cc ${PROJECT_SOURCE_DIR}/src/sim/log_reader.cc
  ${PROJECT_SOURCE_DIR}/src/sim/sensors.cc ${PROJECT_SOURCE_DIR}/src/sim/finger.cc
  ${PROJECT_SOURCE_DIR}/src/sim/random.cc ${PROJECT_SOURCE_DIR}/src/sim/table_friction.cc
  ${PROJECT_SOURCE_DIR}/src/sim/quasi_static_truth.cc ${PROJECT_SOURCE_DIR}/src/sim/exact_sliding_physics.cc
  ${PROJECT_SOURCE_DIR}/src/sim/mujoco_truth.cc ${PROJECT_SOURCE_DIR}/src/sim/truth_backend.cc)
add_library(oms_fuzz_parsers STATIC ${OMS_FUZZ_LIBRARY_SOURCES})
target_include_directories(oms_fuzz_parsers PRIVATE ${PROJECT_SOURCE_DIR}/src PUBLIC ${PROJECT_SOURCE_DIR}/include
  ${PROJECT_BINARY_DIR}/include)
target_include_directories(oms_fuzz_parsers SYSTEM PRIVATE ${OMS_HDF5_INCLUDE_DIRS})
target_link_libraries(oms_fuzz_parsers PUBLIC Eigen3::Eigen PRIVATE yaml-cpp mujoco::mujoco nlohmann_json::nlohmann_json
  ${OMS_HDF5_LIBRARY} SQLite::SQLite3 oms_build_flags)
foreach(name IN LISTS OMS_FUZZ_TARGETS)
  add_executable(${name}_fuzz ${name}_fuzz.cc)
  target_include_directories(${name}_fuzz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name}_fuzz PRIVATE oms_fuzz_parsers oms_build_flags)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()
