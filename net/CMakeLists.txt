# The wire: OSC encoding and decoding, profiles and retargeting maps, UDP sockets, the ingest listener.
jali_library(jali_net ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jali_net PUBLIC jali_vocabulary Eigen3::Eigen PRIVATE jali_coarticulation Threads::Threads)
# Default retargeting maps ship embedded; users copy net/data/*.map and pass --map FILE.
foreach(map vmc vrm1 arkit oculus)
  jali_embed_text(TARGET jali_net FILE ${CMAKE_CURRENT_SOURCE_DIR}/data/${map}.map SYMBOL ${map}_map)
endforeach()
