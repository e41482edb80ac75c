# What feeds a running engine from outside: phonemes over OSC, phonemes on stdin, the live
# recognizer's thread, and the choice among them for a capture stream.
jali_library(jali_live ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jali_live PUBLIC jali_engine jali_speech jali_audio jali_rt jali_vocabulary PRIVATE jali_net)
