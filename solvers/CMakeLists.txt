# odeint's rosenbrock4 needs Boost 1.74's ublas, which does not compile as C++20
# (solvers/rosenbrock4_stepper.h): one C++17 translation unit behind a plain interface.
add_library(obsverify_rosenbrock4 STATIC rosenbrock4_stepper.cc)
set_target_properties(obsverify_rosenbrock4 PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                                       POSITION_INDEPENDENT_CODE ON)
target_link_libraries(obsverify_rosenbrock4 PRIVATE $<BUILD_INTERFACE:obsverify_warnings> Boost::boost)

add_library(obsverify_solvers simulate.cc simulate_ii.cc simulate_sta.cc simulation_options.cc
                              solver_registry.cc cvode_session.cc arithmetic.cc)
obsverify_layer(obsverify_solvers solvers)
target_include_directories(obsverify_rosenbrock4 PUBLIC
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/layers/obsverify_solvers>)
target_link_libraries(obsverify_solvers PUBLIC obsverify_models obsverify_rosenbrock4 fmt::fmt
                      Boost::boost SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
