# The evomesh command, run as a user runs it: test_apps spawns the built binary and checks its exit
# status, stdout, stderr and the files it leaves behind.
if(NOT TARGET evomesh)
  return()
endif()
add_executable(test_apps ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cpp)
target_link_libraries(test_apps PRIVATE Catch2::Catch2WithMain)
target_compile_definitions(test_apps PRIVATE EVOMESH_BIN="$<TARGET_FILE:evomesh>"
                                             EVOMESH_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(test_apps evomesh)
catch_discover_tests(test_apps TEST_PREFIX "apps: ")

# The commands built on the physics library (validate, demo crack-nucleation), run the same way.
add_executable(test_apps_physics ${CMAKE_CURRENT_SOURCE_DIR}/physics_commands_test.cpp)
target_link_libraries(test_apps_physics PRIVATE Catch2::Catch2WithMain)
target_compile_definitions(test_apps_physics PRIVATE EVOMESH_BIN="$<TARGET_FILE:evomesh>")
add_dependencies(test_apps_physics evomesh)
catch_discover_tests(test_apps_physics TEST_PREFIX "apps: ")

# The failure paths (issue 27): what a failed run leaves on disk (nothing), the exit statuses, the
# refusals before a run (an output that is an input, sizes beyond the memory, unknown tags).
add_executable(test_failure_paths ${CMAKE_CURRENT_SOURCE_DIR}/failure_paths_test.cpp)
target_link_libraries(test_failure_paths PRIVATE Catch2::Catch2WithMain)
target_compile_definitions(test_failure_paths PRIVATE EVOMESH_BIN="$<TARGET_FILE:evomesh>")
add_dependencies(test_failure_paths evomesh)
catch_discover_tests(test_failure_paths TEST_PREFIX "apps: ")
