cmake_minimum_required(VERSION 3.20)
project(evomesh VERSION 0.1.0 LANGUAGES CXX)

# Everything defaults to on: a plain `cmake -S . -B build && cmake --build build && ctest --test-dir build`
# builds the libraries, the command, the viewer, the examples and the tests, and runs every test.
option(EVOMESH_BUILD_APPS "Build the evomesh command" ON)
option(EVOMESH_BUILD_VIEWER "Build the interactive viewer (GLFW, Dear ImGui, OpenGL 3.3)" ON)
option(EVOMESH_BUILD_TESTS "Build the Catch2 test suite" ON)
option(EVOMESH_BUILD_EXAMPLES "Build the library examples" ON)
option(EVOMESH_BUILD_BENCH "Build the benchmarks" ON)
option(EVOMESH_BUILD_PYTHON "Build the Python module (pybind11; needs the command's library)" ON)
option(EVOMESH_BENCH_PEERS "Build the peer benchmarks (CGAL, TetGen)" OFF)
option(EVOMESH_WITH_MPI "Build the distributed layer when MPI and METIS are found" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Never -ffast-math or -march=native anywhere: the exact predicates depend on IEEE round-to-nearest.
add_compile_options(-Wall -Wextra -ffp-contract=off)
# GCC 12 flags OpenMesh's own PropertyT<VectorT>::push_back (a default-constructed VectorT is left
# uninitialized by design, then overwritten): not ours, and not silenced by -isystem once inlined.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-maybe-uninitialized)
endif()

include(GNUInstallDirs)
find_package(OpenMesh REQUIRED)            # no version: Debian ships no version file
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

if(EVOMESH_BUILD_TESTS)
  include(CTest)
  enable_testing()
endif()

# The arrows (target_link_libraries): apps, viewer -> demos -> core2d, core3d; examples, bench, tests
# -> core2d, core3d;
# core2d -> common, io, OpenMesh; core3d -> common, io; io -> common; common -> Eigen.
add_subdirectory(common)
add_subdirectory(io)
add_subdirectory(core2d)
add_subdirectory(core3d)
add_subdirectory(physics)
# The distributed layer (distributed/): MPI (Debian's OpenMPI) and METIS. Without them the build is
# serial and says so; `./run` installs both.
set(EVOMESH_HAVE_MPI OFF)
if(EVOMESH_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  find_path(METIS_INCLUDE_DIR metis.h)
  find_library(METIS_LIBRARY metis)
  if(MPI_CXX_FOUND AND METIS_INCLUDE_DIR AND METIS_LIBRARY)
    set(EVOMESH_HAVE_MPI ON)
    find_program(EVOMESH_MPIEXEC NAMES mpirun mpiexec HINTS ${MPI_HOME} PATHS /usr/bin)
    message(STATUS "evomesh: distributed layer on (MPI ${MPI_CXX_VERSION}, METIS ${METIS_LIBRARY})")
    add_subdirectory(distributed)
  else()
    message(STATUS "evomesh: MPI or METIS not found: a serial build (apt-get install libopenmpi-dev openmpi-bin libmetis-dev for the distributed layer)")
  endif()
endif()
if(EVOMESH_BUILD_APPS OR EVOMESH_BUILD_VIEWER)
  add_subdirectory(demos)
endif()
if(EVOMESH_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(EVOMESH_BUILD_PYTHON AND EVOMESH_BUILD_APPS)
  add_subdirectory(python)
endif()
if(EVOMESH_BUILD_VIEWER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/CMakeLists.txt)
  add_subdirectory(viewer)
endif()
if(EVOMESH_BUILD_EXAMPLES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
if(EVOMESH_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(EVOMESH_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# find_package(evomesh) for solvers: libraries, headers and an exported package configuration.
include(CMakePackageConfigHelpers)
install(EXPORT evomeshTargets NAMESPACE evomesh:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/evomesh)
configure_package_config_file(cmake/evomeshConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/evomeshConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/evomesh)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/evomeshConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/evomeshConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/evomeshConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/evomesh)
