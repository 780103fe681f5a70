add_library(obsverify_models loop_config.cc reference.cc)
target_include_directories(obsverify_models PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(obsverify_models PUBLIC obsverify_warnings)
