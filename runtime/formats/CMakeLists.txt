# File formats, readers and writers: audio files, TextGrid, phoneme JSON lines, CSV/JSON/MEL
# exports, and the staged (atomic) writer every output file goes through.
jali_library(jali_formats ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jali_formats PUBLIC jali_pipeline jali_coarticulation jali_vocabulary
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::SNDFILE)
