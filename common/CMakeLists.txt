# evomesh_common: the dimension-free library (Eigen only, no OpenMesh): exact predicates, quality and
# deformation measures, the operation log, field rules, check reports, the rho vocabulary and its
# sparse solver, the movement vocabulary, step control, Jacobi band sweeps and multigrid, and the
# drivers written once for both dimensions (templates instantiated by core2d and core3d).
file(GLOB EVOMESH_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evomesh_common ${EVOMESH_COMMON_SOURCES})
add_library(evomesh::common ALIAS evomesh_common)
target_include_directories(evomesh_common PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/evomesh>)
target_link_libraries(evomesh_common PUBLIC Eigen3::Eigen)
target_compile_definitions(evomesh_common PUBLIC _USE_MATH_DEFINES)
# The exact predicates: IEEE double arithmetic, no contraction into FMA, no fast-math.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/predicates.cpp ${CMAKE_CURRENT_SOURCE_DIR}/predicates_diametral.cpp
  PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-fast-math;-fno-unsafe-math-optimizations")
install(TARGETS evomesh_common EXPORT evomeshTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/evomesh/common
  FILES_MATCHING PATTERN "*.h")
