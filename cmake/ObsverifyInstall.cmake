# `cmake --install build --prefix P` (docs/extending.md §6.4): the libraries, the public headers
# under P/include/obsverify/<layer>/ (so a user includes "solvers/integrators/simulate_system.h"
# as the project does), and the CMake package P/lib/cmake/obsverify/.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(OBSVERIFY_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/obsverify)
set(OBSVERIFY_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/obsverify)

# Library target -> exported name (obsverify::<name>).
set(OBSVERIFY_INSTALLED_TARGETS
    obsverify_io:io obsverify_models:models obsverify_rosenbrock4:rosenbrock4
    obsverify_solvers:solvers obsverify_studies:studies obsverify_replay:replay
    obsverify_spec:spec obsverify_runner:runner obsverify_verify:verify
    obsverify_reports:reports obsverify_api:api obsverify_cli_lib:cli obsverify_main:main)
set(targets)
foreach(pair IN LISTS OBSVERIFY_INSTALLED_TARGETS)
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 target)
  list(GET pair 1 name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  list(APPEND targets ${target})
endforeach()
install(TARGETS ${targets} EXPORT obsverifyTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT obsverifyTargets NAMESPACE obsverify:: DESTINATION ${OBSVERIFY_INSTALL_CMAKEDIR})

# The command line's libraries (reports, api, cli, and main with main()) are installed for
# obsverify_add_executable alone: a model needs none of their headers, so they stay private.

# Public headers: every header of the installed layers (the templates a user instantiates pull
# in most of them) except those only the libraries' own sources include.
set(OBSVERIFY_PRIVATE_HEADERS
    solvers/loop/simulate_loop.h        # the per-observer instantiations behind Simulate()
    solvers/integrators/system_step.h)  # the replay's stepping of a rig plant
foreach(dir io models solvers studies studies/spec studies/runner replay verify)
  obsverify_layer_headers(${dir} headers)  # relative to ${dir}, subfolders included
  foreach(rel IN LISTS headers)
    if(NOT "${dir}/${rel}" IN_LIST OBSVERIFY_PRIVATE_HEADERS)
      get_filename_component(sub ${rel} DIRECTORY)
      install(FILES ${PROJECT_SOURCE_DIR}/${dir}/${rel}
              DESTINATION ${OBSVERIFY_INSTALL_INCLUDEDIR}/${dir}/${sub})
    endif()
  endforeach()
endforeach()

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/obsverifyConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/obsverifyConfig.cmake
                              INSTALL_DESTINATION ${OBSVERIFY_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/obsverifyConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/obsverifyConfig.cmake
              ${PROJECT_BINARY_DIR}/obsverifyConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/ObsverifyFunctions.cmake
        DESTINATION ${OBSVERIFY_INSTALL_CMAKEDIR})
