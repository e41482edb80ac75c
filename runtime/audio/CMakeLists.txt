# Audio devices: capture through PortAudio or RtAudio, file replay at device pace, playback.
jali_library(jali_audio ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jali_audio PUBLIC jali_vocabulary PRIVATE jali_rt PkgConfig::PORTAUDIO PkgConfig::RTAUDIO
  ${CMAKE_DL_LIBS})
