# Real-time primitives: clocks, the SPSC audio ring, wake-ups, thread priority and affinity,
# the allocation/lock guard, platform stall probe, huge-page heap.
jali_library(jali_rt ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jali_rt PUBLIC jali_vocabulary moodycamel Threads::Threads)
