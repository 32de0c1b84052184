find_package(GTest REQUIRED)
include(GoogleTest)

# one executable per concept test file: tests/<module>/<concept>_test.cc
file(GLOB_RECURSE OMS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*_test.cc)
foreach(src IN LISTS OMS_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE oms GTest::gtest_main GTest::gmock nlohmann_json::nlohmann_json oms_build_flags)
  target_compile_definitions(${name} PRIVATE OMS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" OMS_CLI="$<TARGET_FILE:oms_cli>")
  if(src MATCHES "/cli/")
    add_dependencies(${name} oms_cli)  # only the program's own tests need the program built
  endif()
  if(name MATCHES "_slow_test$")
    # long scenario runs: in the main suite, not in the sanitizer pass
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS slow)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120)
  endif()
endforeach()

# a separate project that consumes the installed package with find_package(oms)
add_test(NAME consumer.find_package
  COMMAND ${CMAKE_COMMAND} -DOMS_BINARY_DIR=${PROJECT_BINARY_DIR}
          -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer-test
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(consumer.find_package PROPERTIES TIMEOUT 600 LABELS slow)
