# Claims and verdicts (issue: studies, claims and the report). Empty until then.
add_library(obsverify_verify INTERFACE)
target_link_libraries(obsverify_verify INTERFACE obsverify_studies)
