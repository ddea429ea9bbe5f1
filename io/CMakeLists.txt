# evomesh_io: the neutral element list (MeshData) and the file formats that read and write it (Gmsh
# .msh 2.2/4.1, VTK .vtu/.pvd/.pvtu, Medit .mesh), the boundary descriptions that `evomesh mesh` meshes
# (io/boundary_input.h: .msh, .mesh, Triangle/TetGen .poly, .smesh, STL), JSON, and the mesh summary
# (MeshInfo) and its renderings.
# It knows neither TriMesh nor TetMesh: each core builds its own mesh from a MeshData.
file(GLOB EVOMESH_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evomesh_io ${EVOMESH_IO_SOURCES})
add_library(evomesh::io ALIAS evomesh_io)
find_package(ZLIB REQUIRED)  # compressed .vtu data (Debian's zlib1g-dev)
find_package(Threads REQUIRED)  # large compressed arrays inflate on two threads (io/binary_codec.cpp)
target_link_libraries(evomesh_io PUBLIC evomesh_common PRIVATE ZLIB::ZLIB Threads::Threads)
install(TARGETS evomesh_io EXPORT evomeshTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/evomesh/io
  FILES_MATCHING PATTERN "*.h")
