# One GoogleTest executable per area; ctest runs them all (gtest_discover_tests lists every
# test case, so ctest's summary counts cases rather than executables).
include(GoogleTest)

function(obsverify_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE obsverify_cli_lib GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    OBSVERIFY_BINARY="$<TARGET_FILE:obsverify>"
    OBSVERIFY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} obsverify)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

obsverify_add_test(models_test models_test.cc)
obsverify_add_test(enum_names_test enum_names_test.cc)
obsverify_add_test(euler_test euler_test.cc)
obsverify_add_test(studies_test studies_test.cc)
obsverify_add_test(published_sta_test published_sta_test.cc)
obsverify_add_test(independent_test independent_test.cc)
obsverify_add_test(cli_test cli_test.cc)
# The command-line contract: its regressions and malformed command lines.
obsverify_add_test(cli_contract_test cli_contract_test.cc)
# The malformed lines run in process through cli::MainInProcess (the entry point's objects,
# without MPI), a sample through the binary.
obsverify_add_test(cli_malformed_test cli_malformed_test.cc
                   $<TARGET_OBJECTS:obsverify_cli_entry>)
obsverify_add_test(work_precision_test work_precision_test.cc)
# Rig logs: format, synthesiser, identification, replay, signal tools.
obsverify_add_test(rig_log_test rig_log_test.cc)
obsverify_add_test(rig_synth_test rig_synth_test.cc)
obsverify_add_test(rig_identification_test rig_identification_test.cc)
obsverify_add_test(rig_replay_test rig_replay_test.cc)
obsverify_add_test(rig_signal_test rig_signal_test.cc)
obsverify_add_test(rig_data_test rig_data_test.cc)
obsverify_add_test(closed_loop_jacobian_test closed_loop_jacobian_test.cc)
obsverify_add_test(solver_suite_test solver_suite_test.cc)
obsverify_add_test(integrand_suite_test integrand_suite_test.cc)
obsverify_add_test(event_location_test event_location_test.cc)
obsverify_add_test(sta_sliding_test sta_sliding_test.cc)
obsverify_add_test(cross_solver_test cross_solver_test.cc)
obsverify_add_test(sampled_test sampled_test.cc)
obsverify_add_test(sta_implicit_test sta_implicit_test.cc)
obsverify_add_test(trajectory_cli_test trajectory_cli_test.cc)
obsverify_add_test(solver_cli_test solver_cli_test.cc)
obsverify_add_test(solver_allocation_test solver_allocation_test.cc)
obsverify_add_test(cvode_jacobian_test cvode_jacobian_test.cc)
obsverify_add_test(reference_samples_test reference_samples_test.cc)
# The parameter table and its generic front ends.
obsverify_add_test(parameter_table_test parameter_table_test.cc)

# Studies, claims and the report.
obsverify_add_test(study_machinery_test study_machinery_test.cc)
obsverify_add_test(study_file_test study_file_test.cc)
obsverify_add_test(roundoff_test roundoff_test.cc)
# The parsers' limits: nesting, file kinds and sizes, rig-log memory, TOML pre-checks.
obsverify_add_test(parser_limits_test parser_limits_test.cc)
obsverify_add_test(cli_studies_test cli_studies_test.cc)
obsverify_add_test(reports_test reports_test.cc)
# The report's navigation: claim sections and links, the study tables' claim column, the
# verdict dashboard and its findings.
obsverify_add_test(dashboard_test dashboard_test.cc)
# Study strings on their way to gnuplot: quoted, never run; control characters refused.
obsverify_add_test(plot_injection_test plot_injection_test.cc)
# What the tool writes and what it may replace (docs/cli.md §20).
obsverify_add_test(safe_output_test safe_output_test.cc)
obsverify_add_test(report_folder_test report_folder_test.cc)
# The single-file writers, stdout, trajectory limits and signals (docs/cli.md §2, §20).
obsverify_add_test(write_safety_test write_safety_test.cc)
obsverify_add_test(map_test map_test.cc)
obsverify_add_test(progress_test progress_test.cc)

# MPI (docs/mpi.md): the distributed loop on in-process ranks everywhere; the binary under
# mpirun where MPI was found.
obsverify_add_test(distributed_for_test distributed_for_test.cc)
if(OBSVERIFY_HAVE_MPI)
  obsverify_add_test(mpi_cli_test mpi_cli_test.cc)
  target_compile_definitions(mpi_cli_test PRIVATE OBSVERIFY_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

# The layers are enforced by the include views (top-level CMakeLists.txt): a lower layer that
# includes a higher one does not compile; the same include from the right layer does.
add_test(NAME Layering.SolversCannotIncludeStudies
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only
                 -I${CMAKE_BINARY_DIR}/layers/obsverify_solvers
                 ${CMAKE_CURRENT_SOURCE_DIR}/layering/solvers_includes_studies.cc)
set_tests_properties(Layering.SolversCannotIncludeStudies PROPERTIES WILL_FAIL TRUE)
add_test(NAME Layering.StudiesIncludesStudies
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only
                 -I${CMAKE_BINARY_DIR}/layers/obsverify_studies
                 ${CMAKE_CURRENT_SOURCE_DIR}/layering/studies_includes_studies.cc)

# The loop's Jacobian is visible wherever the loop is (one instantiation of every solver).
obsverify_add_test(jacobian_visibility_test jacobian_visibility_test.cc)
# The pinned arithmetic and its run-time realisations (docs/model.md §4).
obsverify_add_test(arithmetic_test arithmetic_test.cc)
# Batched members in lanes against the scalar loop, and the vector realisation.
obsverify_add_test(lanes_test lanes_test.cc)
# The solvers' shared pieces: registry rows, path metrics, the CVODE adapter.
obsverify_add_test(solvers_structure_test solvers_structure_test.cc)
# Kicks at a time, and departure runs that share the nominal run up to their kick.
obsverify_add_test(departure_runs_test departure_runs_test.cc)
# The tails of tanh and log cosh answered without libm, against the full evaluation.
obsverify_add_test(exact_tails_test exact_tails_test.cc)
# The symbol check belongs to the optimised builds the realisations are measured in; the
# sanitizer build (-O2, instrumented) leaves std::string helpers out of line in the fused unit.
if(NOT OBSVERIFY_SANITIZE)
add_test(NAME arithmetic_symbols
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/arithmetic_symbols.sh ${CMAKE_NM}
                 "$<JOIN:$<TARGET_OBJECTS:obsverify_fused>,:>"
                 $<TARGET_FILE:obsverify_solvers> $<TARGET_FILE:obsverify_models>
                 $<TARGET_FILE:obsverify_rosenbrock4> $<TARGET_FILE:obsverify_studies>
                 $<TARGET_FILE:obsverify_replay> $<TARGET_FILE:obsverify_spec>
                 $<TARGET_FILE:obsverify_runner> $<TARGET_FILE:obsverify_verify>
                 $<TARGET_FILE:obsverify_reports> $<TARGET_FILE:obsverify_cli_lib>)
endif()

# (Not in the sanitizer build: the installed package carries no sanitizer flags for its users.)
if(NOT OBSVERIFY_SANITIZE)
# The installed package from outside: examples/own_model built against a temporary prefix.
add_test(NAME OwnModel.InstalledPackage
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_BINARY_DIR}/tmp -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 -P ${PROJECT_SOURCE_DIR}/cmake/RunOwnModelExample.cmake)
set_tests_properties(OwnModel.InstalledPackage PROPERTIES TIMEOUT 900)
endif()
obsverify_add_test(departure_test departure_test.cc)
obsverify_add_test(relay_test relay_test.cc)
obsverify_add_test(model_studies_test model_studies_test.cc)
obsverify_add_test(models_cli_test models_cli_test.cc)
obsverify_add_test(model_file_test model_file_test.cc)
obsverify_add_test(file_model_test file_model_test.cc)

# C++ models from outside the registry, each linked with obsverify's main as
# obsverify_add_executable links a user's (cmake/ObsverifyFunctions.cmake).
add_executable(user_model_cli user_models/decay_model.cc)
target_link_libraries(user_model_cli PRIVATE obsverify_main)
add_executable(wrong_version_cli user_models/wrong_version_model.cc)
target_link_libraries(wrong_version_cli PRIVATE obsverify_main)
obsverify_add_test(user_model_test user_model_test.cc)
target_compile_definitions(user_model_test PRIVATE
  OBSVERIFY_USER_MODEL_CLI="$<TARGET_FILE:user_model_cli>"
  OBSVERIFY_WRONG_VERSION_CLI="$<TARGET_FILE:wrong_version_cli>")
add_dependencies(user_model_test user_model_cli wrong_version_cli)
if(OBSVERIFY_HAVE_MPI)
  target_compile_definitions(user_model_test PRIVATE OBSVERIFY_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

# The paper's report as a reader opens it: built once (fixture paper_report), then checked with
# a parser (ids, links, contents, collapsed tables, no URL) and, where chromium is installed, in
# a headless browser (the filter of a URL query, a screenshot); docs/report.md.
# The build takes about 45 s in Release and 200 s under the sanitizers on 2 idle cores.
if(NOT Python3_Interpreter_FOUND)
  find_package(Python3 COMPONENTS Interpreter QUIET)
endif()
if(Python3_Interpreter_FOUND)
  add_test(NAME report_paper_build
           COMMAND obsverify reproduce --no-progress --data ${PROJECT_SOURCE_DIR}/data
                   --out ${CMAKE_BINARY_DIR}/report_check)
  set_tests_properties(report_paper_build PROPERTIES FIXTURES_SETUP paper_report TIMEOUT 1800)
  add_test(NAME report_dom_check
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/report_dom_check.py
                   ${CMAKE_BINARY_DIR}/report_check/report.html)
  set_tests_properties(report_dom_check PROPERTIES FIXTURES_REQUIRED paper_report)
  add_test(NAME report_dom_check_cases
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/report_dom_check_test.py)
  add_test(NAME report_browser_check
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_check.py
                   ${CMAKE_BINARY_DIR}/report_check ${CMAKE_BINARY_DIR}/report_screenshot.png)
  set_tests_properties(report_browser_check PROPERTIES FIXTURES_REQUIRED paper_report
                       SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# The relative links of README.md, CONTRIBUTING.md and docs/*.md: files, anchors, none outside
# the repository; and the checker itself on a tree of known broken links.
if(Python3_EXECUTABLE)
  add_test(NAME docs_links
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs_links_check.py
                   ${CMAKE_SOURCE_DIR})
  add_test(NAME docs_links_self_test
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs_links_check.py
                   --self-test)
endif()
