# The streaming engine: streams, workers, lock-free queues, the latency budget, file replay.
jali_library(jali_engine ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jali_engine PUBLIC jali_pipeline jali_sinks jali_audio jali_rt jali_vocabulary moodycamel)
