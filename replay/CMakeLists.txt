# Hardware replay: rig-log I/O (files written atomically), the rig synthesiser, identification, replay through every
# observer and solver.
add_library(obsverify_replay rig_log.cc rig_metrics.cc rig_synth.cc identification.cc
                             level_segments.cc replay.cc smoothed_derivative.cc)
obsverify_layer(obsverify_replay replay)
target_link_libraries(obsverify_replay PUBLIC obsverify_studies PRIVATE Eigen3::Eigen)
