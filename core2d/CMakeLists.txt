# evomesh_core2d: the planar half of the paper over OpenMesh. The only library that sees OpenMesh.
file(GLOB EVOMESH_CORE2D_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evomesh_core2d ${EVOMESH_CORE2D_SOURCES})
add_library(evomesh::core2d ALIAS evomesh_core2d)
target_link_libraries(evomesh_core2d PUBLIC evomesh_common evomesh_io OpenMeshCore)
install(TARGETS evomesh_core2d EXPORT evomeshTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# tri_mesh_editor.h is the operators' door to OpenMesh's mutators, not part of the public API.
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/evomesh/core2d
  FILES_MATCHING PATTERN "*.h" PATTERN "tri_mesh_editor.h" EXCLUDE)
