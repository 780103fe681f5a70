find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

add_library(obsverify_studies
  pole_analysis.cc gain_ratio.cc published_value.cc expression.cc formulas.cc measure.cc
  study.cc toml_reader.cc study_file.cc roundoff.cc study_runner.cc convergence.cc
  control_spectrum.cc work_precision.cc)
target_link_libraries(obsverify_studies PUBLIC obsverify_solvers fmt::fmt
                                               tomlplusplus::tomlplusplus Threads::Threads
                                        PRIVATE PkgConfig::FFTW3)
