# evomesh_core3d: the tetrahedral half of the paper, on flat arrays. It neither links nor includes
# OpenMesh or anything of core2d (tests/CMakeLists.txt checks both).
file(GLOB EVOMESH_CORE3D_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evomesh_core3d ${EVOMESH_CORE3D_SOURCES})
add_library(evomesh::core3d ALIAS evomesh_core3d)
target_link_libraries(evomesh_core3d PUBLIC evomesh_common evomesh_io)
install(TARGETS evomesh_core3d EXPORT evomeshTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/evomesh/core3d
  FILES_MATCHING PATTERN "*.h")
