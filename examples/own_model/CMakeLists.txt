# A project outside obsverify that uses its installed package (docs/extending.md):
#   cmake -S examples/own_model -B own -DCMAKE_PREFIX_PATH=<prefix> && cmake --build own
cmake_minimum_required(VERSION 3.20)
project(own_model LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(obsverify 0.1 REQUIRED)

add_executable(own_model main.cc)
# solvers for SimulateSystem, studies for the convergence arithmetic.
target_link_libraries(own_model PRIVATE obsverify::solvers obsverify::studies)

# The cart as a registered C++ model, with obsverify's whole command line
# (cmake/ObsverifyFunctions.cmake): `cart_verify simulate --model cart_cpp ...`.
obsverify_add_executable(cart_verify MODELS cart_model.cc)
