# Streaming speech DSP, pure: spans in, values out, all state preallocated.
jali_library(jali_analysis ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jali_analysis PUBLIC jali_vocabulary PRIVATE kissfft::kissfft-float)
