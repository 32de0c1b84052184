cmake_minimum_required(VERSION 3.25)
project(oms VERSION 0.1.0 DESCRIPTION "Object Model System: compact physical models of objects for pushing" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OMS_WERROR "Treat compiler warnings as errors" OFF)
option(OMS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OMS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OMS_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(OMS_BUILD_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang; run by scripts/fuzz.sh)" OFF)

include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(mujoco 2.2 REQUIRED)  # the rigid-body truth of the simulator
# the robot layer: Orocos KDL chains loaded from URDF (kdl_parser over urdfdom)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
# kdl_parser's own CMake config drags in the ROS 2 ament/pluginlib machinery (and a Python package at configure
# time) for nothing we use: find the plain library and header instead
# recorded pushes (the MIT push dataset) are HDF5 files; the C library is enough. Found through pkg-config:
# CMake's FindHDF5 test-compiles C, a language this project does not enable
find_package(PkgConfig REQUIRED)
# the knowledge base: the robot's own measurements in SQLite; online identification: nonlinear least squares
find_package(SQLite3 REQUIRED)
find_package(Ceres REQUIRED)
pkg_check_modules(OMS_HDF5 REQUIRED hdf5)
find_library(OMS_HDF5_LIBRARY hdf5 HINTS ${OMS_HDF5_LIBRARY_DIRS} REQUIRED NO_DEFAULT_PATH)
find_library(OMS_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_path(OMS_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)

# warnings and sanitizers apply to everything this project compiles
add_library(oms_build_flags INTERFACE)
target_compile_options(oms_build_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string at -O3 (GCC bug 105329)
  target_compile_options(oms_build_flags INTERFACE -Wno-restrict)
endif()
if(OMS_WERROR)
  target_compile_options(oms_build_flags INTERFACE -Werror)
endif()
if(OMS_SANITIZE)
  target_compile_options(oms_build_flags INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(oms_build_flags INTERFACE -fsanitize=address,undefined)
endif()
if(OMS_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "OMS_BUILD_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # coverage for libFuzzer in every file of the library; the harnesses add the fuzzer's main
  target_compile_options(oms_build_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(oms_build_flags INTERFACE -fsanitize=address,undefined)
endif()

# the library: one target, every module; sources follow include/oms/<module>/<concept>.h
file(GLOB_RECURSE OMS_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cc)
add_library(oms ${OMS_SOURCES})
add_library(oms::oms ALIAS oms)
# the version header comes from project(VERSION): one place to bump it
configure_file(cmake/version.h.in ${PROJECT_BINARY_DIR}/include/oms/version.h @ONLY)
target_include_directories(oms PRIVATE ${PROJECT_SOURCE_DIR}/src PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(oms PUBLIC Eigen3::Eigen PRIVATE yaml-cpp mujoco::mujoco $<BUILD_INTERFACE:oms_build_flags>)
# KDL exports a plain library name, kdl_parser none at all (found above); their headers are in /usr/include
target_include_directories(oms SYSTEM PRIVATE ${OMS_KDL_PARSER_INCLUDE_DIR} ${orocos_kdl_INCLUDE_DIRS})
target_include_directories(oms SYSTEM PRIVATE ${OMS_HDF5_INCLUDE_DIRS})
target_link_libraries(oms PRIVATE ${OMS_HDF5_LIBRARY})
target_link_libraries(oms PRIVATE SQLite::SQLite3 Ceres::ceres)
target_link_libraries(oms PRIVATE ${OMS_KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
set_target_properties(oms PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME oms)

# the command-line program
file(GLOB OMS_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/*.cc)
add_executable(oms_cli ${OMS_CLI_SOURCES})
set_target_properties(oms_cli PROPERTIES OUTPUT_NAME oms RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(oms_cli PRIVATE oms nlohmann_json::nlohmann_json CLI11::CLI11 oms_build_flags)
# the program quotes its input in error lines through the library's private one-line helper (header only)
target_include_directories(oms_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)

if(OMS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OMS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(OMS_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# installation: library, headers, CMake package config, bin/oms
install(TARGETS oms EXPORT omsTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS oms_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/oms DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/oms/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/oms)
install(EXPORT omsTargets NAMESPACE oms:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/oms)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/omsConfig.cmake.in ${PROJECT_BINARY_DIR}/omsConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/oms)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/omsConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/omsConfig.cmake ${PROJECT_BINARY_DIR}/omsConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/oms)

# the replay viewer (issue 9, docs/viewer.md): its JavaScript bundle and the browser test, both optional
include(${PROJECT_SOURCE_DIR}/web/CMakeLists.txt)
