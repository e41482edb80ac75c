# The product's centre: one co-articulation solver, two drivers (the streaming VoicePipeline and
# the offline render), the JA/LI field and the analysis tables they share.
jali_library(jali_pipeline ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jali_pipeline PUBLIC jali_analysis jali_coarticulation jali_vocabulary)
