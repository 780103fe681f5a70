add_library(obsverify_studies
  pole_analysis.cc gain_ratio.cc work_precision.cc
  rig_log.cc rig_metrics.cc rig_synth.cc identification.cc replay.cc smoothed_derivative.cc
  spectrum.cc
  published_value.cc expression.cc formulas.cc measure.cc study.cc toml_reader.cc study_file.cc
  roundoff.cc study_runner.cc convergence.cc)
target_link_libraries(obsverify_studies PUBLIC obsverify_solvers fmt::fmt
                                               tomlplusplus::tomlplusplus Threads::Threads
                                        PRIVATE Eigen3::Eigen PkgConfig::FFTW3)
