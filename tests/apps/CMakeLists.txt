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
