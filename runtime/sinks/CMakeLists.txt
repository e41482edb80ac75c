# Frame sinks: the sink thread and what it writes to (CSV, JSON lines, the meter), and the one OSC send path (FrameSender; Publisher runs one on a thread of its own).
jali_library(jali_sinks ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jali_sinks PUBLIC jali_formats jali_net jali_vocabulary PRIVATE jali_rt Threads::Threads)
