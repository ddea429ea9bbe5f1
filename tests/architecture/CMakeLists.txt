# The layers of the house (STYLE.md): core2d -> common, io, OpenMesh; core3d -> common, io;
# io -> common; common -> Eigen. Two tests keep the arrows true: one over the link closure CMake
# computes (written here at configure time), one over the source includes (followed recursively).
# A third keeps the library's messages free of the command: no flag names, no UsageError.

# The transitive link closure of a target, as a list of target and library names.
function(evomesh_link_closure target out)
  set(seen "")
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo item)
    if(item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${item})
    if(TARGET ${item})
      get_target_property(libs ${item} LINK_LIBRARIES)
      get_target_property(ilibs ${item} INTERFACE_LINK_LIBRARIES)
      foreach(lib IN LISTS libs ilibs)
        if(lib AND NOT lib MATCHES "NOTFOUND$" AND NOT lib MATCHES "^\\$<")
          list(APPEND todo ${lib})
        endif()
      endforeach()
    endif()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

set(closures "")
foreach(target evomesh_common evomesh_io evomesh_core2d evomesh_core3d)
  evomesh_link_closure(${target} closure)
  string(APPEND closures "${target}: ${closure}\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/link_closures.txt "${closures}")

add_test(NAME "architecture: the link arrows (core3d, io and common never link OpenMesh or core2d)"
  COMMAND ${CMAKE_COMMAND} -DCLOSURES=${CMAKE_CURRENT_BINARY_DIR}/link_closures.txt
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_links.cmake)
add_test(NAME "architecture: the include arrows (core3d, io and common never include OpenMesh or core2d)"
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
add_test(NAME "architecture: the library's messages name no command-line flag"
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_messages.cmake)
add_test(NAME "architecture: no test case's name holds a semicolon (CTest would split it and run nothing)"
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_test_names.cmake)
