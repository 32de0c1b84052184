# A separate project that uses an installed oms through find_package: the contract of `cmake --install`.
cmake_minimum_required(VERSION 3.25)
project(oms_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(oms 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE oms::oms)
