# evomesh_physics: the solvers that drive the paper's examples (section 9, crack nucleation: plane-strain
# elasticity and Mullins surface diffusion), their validation against the linear theory, and the crack
# nucleation driver that couples them to the dynamic cycle. It uses the core; the core never knows it.
file(GLOB EVOMESH_PHYSICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evomesh_physics ${EVOMESH_PHYSICS_SOURCES})
add_library(evomesh::physics ALIAS evomesh_physics)
target_link_libraries(evomesh_physics PUBLIC evomesh_core2d)
install(TARGETS evomesh_physics EXPORT evomeshTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/evomesh/physics
  FILES_MATCHING PATTERN "*.h")
