# The harness behind `jali bench`: material, simulated devices, runs, reports, traces.
jali_library(jali_bench ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jali_bench PUBLIC jali_engine jali_sinks jali_net jali_rt jali_vocabulary nlohmann_json::nlohmann_json
  PRIVATE jali_analysis jali_pipeline jali_formats)
