# evomesh_physics: the solvers that drive the paper's examples (section 9, crack nucleation: plane-strain
# elasticity and Mullins surface diffusion; section 4, vortex shedding: Taylor-Hood Navier-Stokes in
# navier_stokes.cpp with the Schafer-Turek benchmark setup in schaefer_turek.cpp), their validation, and
# the crack nucleation driver that couples them to the dynamic cycle. It uses the core; the core never
# knows it. Every .cpp here is a source (the glob below).
# Eigen's SparseLU solves the Navier-Stokes saddle systems: no package beyond Eigen is needed.
file(GLOB EVOMESH_PHYSICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evomesh_physics ${EVOMESH_PHYSICS_SOURCES})
add_library(evomesh::physics ALIAS evomesh_physics)
target_link_libraries(evomesh_physics PUBLIC evomesh_core2d)
install(TARGETS evomesh_physics EXPORT evomeshTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/evomesh/physics
  FILES_MATCHING PATTERN "*.h")
