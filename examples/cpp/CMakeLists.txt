# Using gammarl from a project of your own: find the installed package and link its targets.
#
#   cmake --install build --prefix /opt/gammarl          # in gammarl's checkout
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=/opt/gammarl
#   cmake --build build-example
#
# gammarl::core is the environment interface (no LibTorch); gammarl::gammarl is everything,
# the trainers included.
cmake_minimum_required(VERSION 3.25)
project(gammarl_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(gammarl 0.1 REQUIRED)

# The library API: register the environment, train it.
add_executable(train_corridor train_corridor.cpp)
target_link_libraries(train_corridor PRIVATE gammarl::gammarl)

# A plug-in for the command line: only the environment interface.
add_library(corridor_plugin MODULE corridor_plugin.cpp)
target_link_libraries(corridor_plugin PRIVATE gammarl::core)
set_target_properties(corridor_plugin PROPERTIES CXX_VISIBILITY_PRESET hidden PREFIX "lib")
