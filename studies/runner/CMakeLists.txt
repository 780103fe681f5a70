# Runs a study (its runs, ensembles, derived rows and synthesised rig runs) over all cores.
add_library(obsverify_runner study_runner.cc run_key.cc departure_figures.cc model_jobs.cc
                            model_results.cc)
obsverify_layer(obsverify_runner studies/runner)
target_link_libraries(obsverify_runner PUBLIC obsverify_spec)
