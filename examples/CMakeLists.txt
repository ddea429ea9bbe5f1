# Library examples a solver author can copy; built with everything and run by the tests.
add_executable(solver_coupling solver_coupling.cpp)
target_link_libraries(solver_coupling PRIVATE evomesh_core2d)
if(EVOMESH_BUILD_TESTS AND TARGET evomesh)
  add_test(NAME "examples: solver_coupling"
           COMMAND ${CMAKE_COMMAND} -DEVOMESH=$<TARGET_FILE:evomesh> -DEXAMPLE=$<TARGET_FILE:solver_coupling> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_example.cmake)
endif()
# The Python twin (examples/solver_coupling.py), with the module of this build.
if(EVOMESH_BUILD_TESTS AND TARGET _evomesh)
  add_test(NAME "examples: solver_coupling.py" COMMAND ${EVOMESH_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/solver_coupling.py)
  set_tests_properties("examples: solver_coupling.py" PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()
