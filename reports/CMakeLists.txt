# The report library: renders finished results (JSON, tables, HTML/Markdown/CSV documents,
# gnuplot figures).
add_library(obsverify_reports result_json.cc study_json.cc convergence_json.cc claims_json.cc
                              report_document.cc html_assets.cc report_sections.cc
                              ladder_sections.cc figure_sections.cc report_folder.cc xml_escape.cc
                              report_writer.cc map_report.cc map_sections.cc svg_heatmap.cc
                              gnuplot.cc process.cc departure_section.cc model_sections.cc
                              parameter_json.cc parameter_document.cc model_run_json.cc
                              matrix_section.cc svg_strip.cc claim_links.cc dashboard.cc)
obsverify_layer(obsverify_reports reports)
target_link_libraries(obsverify_reports PUBLIC obsverify_verify fmt::fmt
                                               nlohmann_json::nlohmann_json)
# The version a report folder's marker names (reports/report_folder.h).
target_compile_definitions(obsverify_reports PRIVATE OBSVERIFY_VERSION="${PROJECT_VERSION}")
