# odeint's rosenbrock4 needs Boost 1.74's ublas, which does not compile as C++20
# (integrators/rosenbrock4_stepper.h): one C++17 translation unit behind a plain interface.
add_library(obsverify_rosenbrock4 STATIC integrators/rosenbrock4_stepper.cc)
set_target_properties(obsverify_rosenbrock4 PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                                       POSITION_INDEPENDENT_CODE ON)
target_link_libraries(obsverify_rosenbrock4 PRIVATE $<BUILD_INTERFACE:obsverify_warnings> Boost::boost)

# The fused realisation (docs/model.md §4): the Euler loop and the two model sources it needs,
# compiled a second time with FMA contraction. Every translation unit of this library is built
# with obsverify renamed to obsverify_fused, so none of its inline or template code can stand in
# for the pinned copy at link time (tests/arithmetic_symbols.sh);
# realisations/fused_forwarders.cc gives it the pinned functions it calls. It runs only where
# CpuHasFma(). x86-64 needs -mfma for the instruction; AArch64 has FMA in its base set; elsewhere
# CpuHasFma() is false and --arith fused is refused. GCC forms FMAs in its widening-multiply
# pass, gated on -fexpensive-optimizations (on from -O2): given here so that at -O1 (the
# sanitizer build) `fused` is contracted too. The flags come from an interface library linked
# after obsverify_warnings, so they follow its -ffp-contract=off on the command line and win.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(OBSVERIFY_FUSED_FLAGS -fexpensive-optimizations -mfma -ffp-contract=fast)
else()
  set(OBSVERIFY_FUSED_FLAGS -fexpensive-optimizations -ffp-contract=fast)
endif()
add_library(obsverify_fused_flags INTERFACE)
target_compile_options(obsverify_fused_flags INTERFACE ${OBSVERIFY_FUSED_FLAGS})
add_library(obsverify_fused OBJECT realisations/simulate_fused.cc ../models/loop_config.cc
                                   ../models/reference.cc)
# The reference stays an out-of-line call in the loop (models/reference.h).
target_compile_definitions(obsverify_fused PRIVATE obsverify=obsverify_fused
                           OBSVERIFY_REFERENCE_NOINLINE)
target_include_directories(obsverify_fused PRIVATE ${CMAKE_BINARY_DIR}/layers/obsverify_solvers)
target_link_libraries(obsverify_fused PRIVATE obsverify_warnings fmt::fmt Boost::boost
                      obsverify_fused_flags)

add_library(obsverify_solvers
            # the options, the registry and the result (the public face of the layer)
            simulation_options.cc solver_registry.cc option_parameters.cc
            # integrators/: every solver on any system
            integrators/cvode_session.cc
            # loop/: the paper's closed loop on every solver, and its lanes
            loop/simulate.cc loop/simulate_ii.cc loop/simulate_sta.cc loop/simulate_sta_implicit.cc
            loop/lane_euler_sta.cc loop/reference_sample_cache.cc
            # realisations/: other arithmetic of the same loop, departures from its invariant
            realisations/arithmetic.cc realisations/simulate_arith.cc
            realisations/fused_forwarders.cc $<TARGET_OBJECTS:obsverify_fused>
            realisations/departure_runs.cc realisations/vector_math.cc
            # systems/: the model registry and every model as a system of the solvers
            systems/model_registry.cc systems/pendulum_model.cc systems/relay_model.cc
            systems/file_model.cc systems/file_system.cc systems/file_model_tap.cc
            systems/file_model_run_1.cc systems/file_model_run_2.cc systems/file_model_run_3.cc
            systems/file_model_run_4.cc systems/file_model_run_5.cc systems/file_model_run_6.cc
            systems/file_model_run_7.cc systems/file_model_run_8.cc)
# The vector realisation (realisations/vector_math.h): glibc's libmvec on x86-64;
# realisations/vector_math.cc alone is built with -mavx2 (for the __m256d argument of its calls)
# and includes no project header.
include(CheckLibraryExists)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  check_library_exists(mvec _ZGVdN4v_tanh "" OBSVERIFY_HAVE_LIBMVEC)
endif()
if(OBSVERIFY_HAVE_LIBMVEC)
  set_source_files_properties(realisations/vector_math.cc PROPERTIES COMPILE_OPTIONS "-mavx2"
                              COMPILE_DEFINITIONS OBSVERIFY_HAVE_LIBMVEC)
endif()
obsverify_layer(obsverify_solvers solvers)
target_include_directories(obsverify_rosenbrock4 PUBLIC
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/layers/obsverify_solvers>)
target_link_libraries(obsverify_solvers PUBLIC obsverify_models obsverify_rosenbrock4 fmt::fmt
                      Boost::boost SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
if(OBSVERIFY_HAVE_LIBMVEC)
  target_link_libraries(obsverify_solvers PRIVATE mvec)
endif()
