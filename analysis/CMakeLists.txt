# Streaming speech DSP, pure: spans in, values out, all state preallocated.
jali_library(jali_analysis ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jali_analysis ${JALI_LIB_SCOPE} jali_coarticulation kissfft::kissfft-float)
