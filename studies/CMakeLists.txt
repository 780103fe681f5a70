# The numerical studies: pole analysis, gain ratios, convergence ladders, work-precision,
# round-off ensembles, spectra. The study-file language is studies/spec/, the runner
# studies/runner/.
add_library(obsverify_studies pole_analysis.cc gain_ratio.cc work_precision.cc spectrum.cc
                              roundoff.cc member_batches.cc convergence.cc
                              watched_run.cc map.cc progress.cc distributed_for.cc
                              result_codec.cc work_limits.cc departure.cc
                              printed_digits.cc model_roundoff.cc model_map.cc model_codec.cc
                              model_convergence.cc model_work_precision.cc)
obsverify_layer(obsverify_studies studies)
target_link_libraries(obsverify_studies PUBLIC obsverify_solvers fmt::fmt Threads::Threads
                                        PRIVATE Eigen3::Eigen PkgConfig::FFTW3)
# (the progress line is erased by the signal handler of io/)
target_link_libraries(obsverify_studies PUBLIC obsverify_io)
