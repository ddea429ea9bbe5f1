# The evomesh command: parse arguments, fill options, call the libraries, write files. Everything but
# main is the library evomesh_cli, which the Python module links too (apps/in_place.h: the commands
# that change a mesh, run on a mesh in memory).
file(GLOB EVOMESH_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM EVOMESH_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(evomesh_cli STATIC ${EVOMESH_APP_SOURCES})
set_target_properties(evomesh_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
# evomesh_physics: the crack nucleation demo and `evomesh validate` (it is outside the core; the
# command may use it, the core never does).
target_link_libraries(evomesh_cli PUBLIC evomesh_demos evomesh_physics evomesh_core3d evomesh_core2d)
if(EVOMESH_HAVE_MPI)
  # `mpirun -np P evomesh refine ...` (apps/distributed_run.h)
  target_link_libraries(evomesh_cli PUBLIC evomesh_distributed)
  target_compile_definitions(evomesh_cli PRIVATE EVOMESH_WITH_MPI=1)
endif()
add_executable(evomesh main.cpp)
target_link_libraries(evomesh PRIVATE evomesh_cli)
install(TARGETS evomesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
