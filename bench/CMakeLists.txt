add_executable(obsverify-bench closed_loop_benchmark.cc rig_log_benchmark.cc lanes_benchmark.cc
                               throughput_benchmark.cc cvode_jacobian_benchmark.cc
                               departure_benchmark.cc model_file_bench.cc)
target_link_libraries(obsverify-bench PRIVATE obsverify_cli_lib benchmark::benchmark)
target_include_directories(obsverify-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(obsverify-bench PRIVATE OBSVERIFY_BINARY="$<TARGET_FILE:obsverify>"
                           OBSVERIFY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(obsverify-bench obsverify)

add_executable(obsverify-plain plain_loop_main.cc)
target_include_directories(obsverify-plain PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(obsverify-plain PRIVATE obsverify_warnings)
