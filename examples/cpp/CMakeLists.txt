# A consumer of the installed package: find_package + the exported target, nothing else.
cmake_minimum_required(VERSION 3.16)
project(quadcopter_example LANGUAGES CXX)

find_package(quadcopter 0.1 REQUIRED)

add_executable(hover_example hover_example.cpp)
target_link_libraries(hover_example PRIVATE quadcopter::quadcopter)

add_executable(flight_example flight_example.cpp)
target_link_libraries(flight_example PRIVATE quadcopter::quadcopter)

add_executable(sensed_wind_example sensed_wind_example.cpp)
target_link_libraries(sensed_wind_example PRIVATE quadcopter::quadcopter)
