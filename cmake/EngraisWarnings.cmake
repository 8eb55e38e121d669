# Warnings and sanitizers for every Engrais target (generated fastddsgen code opts out of -Werror).
add_library(engrais_warnings INTERFACE)
target_compile_options(engrais_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(ENGRAIS_WERROR)
  target_compile_options(engrais_warnings INTERFACE -Werror)
endif()

if(ENGRAIS_SANITIZE)
  add_compile_options(-fsanitize=${ENGRAIS_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${ENGRAIS_SANITIZE})
endif()

# engrais_add_subdirectories(): adds every immediate subfolder that has a CMakeLists.txt, so that
# a new algorithm, component or test folder needs no edit of its parent.
function(engrais_add_subdirectories)
  file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child IN LISTS children)
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()
