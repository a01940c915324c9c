# rk4_step against the hand-written loop in a consumer of the *installed* package (issue 31):
# find_package + the exported target, this project's own Release flags, nothing of the build tree
# but the baseline header. benchmarks/run.sh installs the package and runs it.
cmake_minimum_required(VERSION 3.16)
project(quadcopter_consumer_bench LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(quadcopter 0.1 REQUIRED)

add_executable(rk4_consumer rk4_consumer.cpp)
target_include_directories(rk4_consumer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(rk4_consumer PRIVATE quadcopter::quadcopter)
