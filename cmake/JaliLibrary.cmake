# jali_library(<name> <folder> [RECURSE]): one static library per folder, its sources globbed
# so that adding a file (one concept per file) needs no CMake edit.
# A folder that so far holds only headers becomes an INTERFACE library.
function(jali_library name folder)
  if("RECURSE" IN_LIST ARGN)
    file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${folder}/*.cpp)
  else()
    file(GLOB srcs CONFIGURE_DEPENDS ${folder}/*.cpp)
  endif()
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
    set(JALI_LIB_SCOPE PUBLIC PARENT_SCOPE)
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_SOURCE_DIR})
    set(JALI_LIB_SCOPE INTERFACE PARENT_SCOPE)
  endif()
endfunction()
