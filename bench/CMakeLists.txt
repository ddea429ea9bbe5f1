# Benchmarks (never tests: nothing here asserts on time). scripts/bench.sh builds and runs them.
#   bench_evomesh   the evomesh workloads, linked to the library only
#   bench_cgal      the CGAL peers (EVOMESH_BENCH_PEERS=ON), linked to CGAL only: the library never
#                   depends on a peer
#   bench_tetgen    the TetGen peer of W6 (EVOMESH_BENCH_PEERS=ON), linked to TetGen only
add_executable(bench_evomesh bench_evomesh.cpp)
target_include_directories(bench_evomesh PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_evomesh PRIVATE evomesh_core2d evomesh_core3d)

if(EVOMESH_BENCH_PEERS)
  find_package(CGAL QUIET)
  if(CGAL_FOUND)
    add_executable(bench_cgal bench_cgal.cpp)
    target_include_directories(bench_cgal PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(bench_cgal PRIVATE CGAL::CGAL)
    target_compile_definitions(bench_cgal PRIVATE CGAL_NDEBUG NDEBUG)
  else()
    message(WARNING "EVOMESH_BENCH_PEERS: CGAL not found (apt-get install libcgal-dev); bench_cgal is not built")
  endif()
  # Debian's libtet1.5-dev: tetgen.h and libtet.so, no CMake or pkg-config file.
  find_path(TETGEN_INCLUDE_DIR tetgen.h)
  find_library(TETGEN_LIBRARY tet)
  if(TETGEN_INCLUDE_DIR AND TETGEN_LIBRARY)
    add_executable(bench_tetgen bench_tetgen.cpp)
    target_include_directories(bench_tetgen PRIVATE ${PROJECT_SOURCE_DIR} ${TETGEN_INCLUDE_DIR})
    target_link_libraries(bench_tetgen PRIVATE ${TETGEN_LIBRARY})
    target_compile_definitions(bench_tetgen PRIVATE NDEBUG)
  else()
    message(WARNING "EVOMESH_BENCH_PEERS: TetGen not found (apt-get install libtet1.5-dev); bench_tetgen is not built")
  endif()
endif()
