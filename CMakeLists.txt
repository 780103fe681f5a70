cmake_minimum_required(VERSION 3.20)
project(obsverify VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OBSVERIFY_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(OBSVERIFY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OBSVERIFY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OBSVERIFY_BUILD_BENCH "Build the Google Benchmark suite" ON)
# MPI (docs/mpi.md): AUTO uses it when found, ON requires it, OFF never looks. Without it the
# program builds and runs exactly as with threads alone.
set(OBSVERIFY_MPI AUTO CACHE STRING "Distribute study, verify and roundoff over MPI ranks: AUTO, ON, OFF")
set_property(CACHE OBSVERIFY_MPI PROPERTY STRINGS AUTO ON OFF)
# libFuzzer harnesses (fuzz/, `make fuzz`): clang only, every library instrumented for the
# fuzzer with ASan and UBSan, toml++ header-only (docs/fuzzing.md).
option(OBSVERIFY_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang)" OFF)

# Every target of the project gets the same warnings; third-party headers are SYSTEM.
add_library(obsverify_warnings INTERFACE)
target_compile_options(obsverify_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${OBSVERIFY_WERROR}>:-Werror>)
# The pinned arithmetic (docs/model.md §4): no FMA contraction and no fast-math on any compiler
# or architecture, so a figure is a function of the source, not of -march. The one exception is
# the fused realisation's translation unit (solvers/CMakeLists.txt), chosen at run time.
target_compile_options(obsverify_warnings INTERFACE -ffp-contract=off -fno-fast-math)
if(OBSVERIFY_SANITIZE)
  target_compile_options(obsverify_warnings INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(obsverify_warnings INTERFACE -fsanitize=address,undefined)
  # Sanitized executables are linked as position-dependent: their ASan and UBSan metadata holds
  # 1.16 million relative relocations, which a PIE applies (and copies pages for) at every
  # start, 0.19 s against 0.12 s per process here, and the tests start thousands of processes.
  target_link_options(obsverify_warnings INTERFACE
                      $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-no-pie>)
endif()
if(OBSVERIFY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "OBSVERIFY_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # The libraries get the fuzzer's coverage instrumentation without its main; the harnesses
  # link -fsanitize=fuzzer (fuzz/CMakeLists.txt). NDEBUG is undone so that our assertions are
  # findings too.
  target_compile_options(obsverify_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=all -UNDEBUG)
  target_link_options(obsverify_warnings INTERFACE -fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.70 REQUIRED)
find_package(SUNDIALS 6 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
# Debian's toml++ is a compiled library; the fuzz build uses the same headers header-only
# instead (studies/spec/CMakeLists.txt), so that the parser is instrumented. Its internal
# assertions stay compiled out, as they are in Debian's library (which reports a = [1,}] as a
# syntax error where they would abort): what toml++ does then, a memory error or undefined
# behaviour such as its __builtin_unreachable(), is still a finding (docs/fuzzing.md).
if(OBSVERIFY_FUZZ)
  add_library(obsverify_toml_header_only INTERFACE)
  get_target_property(toml_include tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
  if(toml_include)
    target_include_directories(obsverify_toml_header_only SYSTEM INTERFACE ${toml_include})
  endif()
  # (studies/spec/toml_reader.h defines TOML_ASSERT away: CMake drops a function-like definition)
  target_compile_definitions(obsverify_toml_header_only INTERFACE TOML_HEADER_ONLY=1
                             OBSVERIFY_TOML_NO_ASSERT=1)
endif()
find_package(Threads REQUIRED)
# The C bindings of MPI (the C++ ones left OpenMPI long ago); FindMPI's C component needs the
# C language, which the project otherwise does not use.
set(OBSVERIFY_HAVE_MPI OFF)
if(OBSVERIFY_MPI STREQUAL "ON")
  enable_language(C)
  find_package(MPI REQUIRED COMPONENTS C)
  set(OBSVERIFY_HAVE_MPI ON)
elseif(OBSVERIFY_MPI STREQUAL "AUTO")
  include(CheckLanguage)
  check_language(C)
  if(CMAKE_C_COMPILER)
    enable_language(C)
    find_package(MPI QUIET COMPONENTS C)
    set(OBSVERIFY_HAVE_MPI ${MPI_C_FOUND})
  endif()
elseif(NOT OBSVERIFY_MPI STREQUAL "OFF")
  message(FATAL_ERROR "OBSVERIFY_MPI must be AUTO, ON or OFF, not '${OBSVERIFY_MPI}'")
endif()
message(STATUS "obsverify: MPI ranks (OBSVERIFY_MPI=${OBSVERIFY_MPI}): ${OBSVERIFY_HAVE_MPI}")
# FFTW ships no CMake package on Debian; its pkg-config file is the supported way in.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
include(cmake/ObsverifyPython.cmake)

# The binary lives at build/obsverify (docs/cli.md); scripts depend on that path.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The folders are the pipeline, one library each, with one-way dependencies:
#   io <- models <- solvers <- studies <- replay <- studies/spec <- studies/runner <- verify
#      <- reports <- api <- cli
# io is generic file safety (bounded reading, atomic writes, owned folders) that every layer
# may use. replay sits below studies/spec and studies/runner because a study file can describe
# a synthesised rig run ([[rig_run]]: spec/ reads its options into replay's RigSynthOptions and
# runner/ synthesises and replays it); the rig tools themselves need only studies/ and io/.
# api is what the two front ends, the command line and the Python module, share; neither
# includes the other.
# Each library sees only the headers of its own layer and of the layers below it: its include
# path is a view (build/layers/<target>/) holding links to exactly those headers, so a wrong
# include fails the build, also from the header-only templates.
set(OBSVERIFY_LAYERS io models solvers studies replay studies/spec studies/runner verify reports
    api cli)
# The headers of one layer, relative to its folder: those of its subfolders too (solvers/loop/),
# except a subfolder that is a layer of its own (studies/spec/ is not part of studies).
function(obsverify_layer_headers dir out)
  file(GLOB_RECURSE headers RELATIVE ${PROJECT_SOURCE_DIR}/${dir} CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/${dir}/*.h)
  foreach(other IN LISTS OBSVERIFY_LAYERS)
    string(FIND "${other}" "${dir}/" at)
    if(at EQUAL 0)
      string(LENGTH "${dir}/" skip)
      string(SUBSTRING "${other}" ${skip} -1 nested)
      list(FILTER headers EXCLUDE REGEX "^${nested}/")
    endif()
  endforeach()
  set(${out} ${headers} PARENT_SCOPE)
endfunction()
function(obsverify_layer target layer)
  set(view ${CMAKE_BINARY_DIR}/layers/${target})
  file(REMOVE_RECURSE ${view})
  foreach(dir IN LISTS OBSVERIFY_LAYERS)
    obsverify_layer_headers(${dir} headers)
    file(MAKE_DIRECTORY ${view}/${dir})
    foreach(rel IN LISTS headers)
      get_filename_component(sub ${view}/${dir}/${rel} DIRECTORY)
      file(MAKE_DIRECTORY ${sub})
      file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${dir}/${rel} ${view}/${dir}/${rel} SYMBOLIC)
    endforeach()
    if(dir STREQUAL layer)
      break()
    endif()
  endforeach()
  # Installed, the same include paths are P/include/obsverify/ (cmake/ObsverifyInstall.cmake);
  # the project's warnings are not imposed on a user's build.
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${view}>
                                              $<INSTALL_INTERFACE:include/obsverify>)
  target_link_libraries(${target} PUBLIC $<BUILD_INTERFACE:obsverify_warnings>)
endfunction()

add_subdirectory(io)
add_subdirectory(models)
add_subdirectory(solvers)
add_subdirectory(studies)
add_subdirectory(replay)
add_subdirectory(studies/spec)
add_subdirectory(studies/runner)
add_subdirectory(verify)
add_subdirectory(reports)
add_subdirectory(api)
add_subdirectory(cli)
if(OBSVERIFY_FUZZ)
  add_subdirectory(fuzz)
else()
  include(cmake/ObsverifyInstall.cmake)  # (the fuzz build's libraries are not for installing)
endif()
if(OBSVERIFY_PYTHON)
  add_subdirectory(python)
endif()

if(OBSVERIFY_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(OBSVERIFY_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
