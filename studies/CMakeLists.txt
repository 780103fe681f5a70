add_library(obsverify_studies pole_analysis.cc gain_ratio.cc work_precision.cc
                              rig_log.cc rig_metrics.cc rig_synth.cc identification.cc replay.cc
                              smoothed_derivative.cc spectrum.cc)
target_link_libraries(obsverify_studies PUBLIC obsverify_solvers PRIVATE fmt::fmt Eigen3::Eigen
                                               PkgConfig::FFTW3)
