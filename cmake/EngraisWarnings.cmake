# Warnings and sanitizers for every Engrais target (generated fastddsgen code opts out of -Werror).
add_library(engrais_warnings INTERFACE)
target_compile_options(engrais_warnings INTERFACE -Wall -Wextra -Wpedantic)
# GCC 12 reports std::string concatenation as overlapping memcpy at -O3 (GCC bug 105329), a false
# positive that -Werror would turn into a broken build.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(engrais_warnings INTERFACE -Wno-restrict)
endif()
if(ENGRAIS_WERROR)
  target_compile_options(engrais_warnings INTERFACE -Werror)
  # Boost.Asio (the Foxglove server) uses std::atomic_thread_fence, which ThreadSanitizer does not
  # model; GCC 12 says so with -Wtsan. The warning stays visible in a thread-sanitized build but does
  # not break it: the code is third-party, and a race report through such a fence would need a look.
  if(ENGRAIS_SANITIZE MATCHES "thread" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
     AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12)
    target_compile_options(engrais_warnings INTERFACE -Wno-error=tsan)
  endif()
endif()

if(ENGRAIS_SANITIZE)
  add_compile_options(-fsanitize=${ENGRAIS_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${ENGRAIS_SANITIZE})
endif()

# ENGRAIS_SKIP: folders (relative to the top, e.g. "algorithms/findlines;tests/findlines") to leave out
# of a build, for working on one part while another is mid-change.
set(ENGRAIS_SKIP "" CACHE STRING "Folders to leave out of the build")

# engrais_add_subdirectories(): adds every immediate subfolder that has a CMakeLists.txt, so that
# a new algorithm, component or test folder needs no edit of its parent.
function(engrais_add_subdirectories)
  file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child IN LISTS children)
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${child})
    if(rel IN_LIST ENGRAIS_SKIP)
      message(STATUS "Skipping ${rel} (ENGRAIS_SKIP)")
    elseif(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()
