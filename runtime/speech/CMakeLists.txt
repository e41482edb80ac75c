# Speech engines: espeak-ng (G2P, synthesis, talking characters), pocketsphinx (recognition,
# alignment), cloud TTS relays, and the accuracy scoring used by their tests.
jali_library(jali_speech ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jali_speech PUBLIC jali_pipeline jali_coarticulation jali_vocabulary
  PRIVATE jali_analysis jali_formats nlohmann_json::nlohmann_json PkgConfig::ESPEAK_NG pocketsphinx_deps)
