# One test executable per family of operators (each OpenMesh translation unit costs ~7 s to compile).
find_package(Catch2 2 REQUIRED)
include(Catch)
find_library(GMP_LIBRARY gmp REQUIRED)
find_library(GMPXX_LIBRARY gmpxx REQUIRED)

# Each family links only the libraries it tests (test_core3d without core2d, test_common without
# either core), so a test that reaches across the layers does not build.
function(evomesh_test_family name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${name} ${sources})
  target_link_libraries(test_${name} PRIVATE Catch2::Catch2WithMain ${ARGN})
  target_compile_definitions(test_${name} PRIVATE EVOMESH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  catch_discover_tests(test_${name} TEST_PREFIX "${name}: ")
endfunction()

evomesh_test_family(common evomesh_common ${GMPXX_LIBRARY} ${GMP_LIBRARY})
evomesh_test_family(core2d evomesh_core2d)
evomesh_test_family(core3d evomesh_core3d)
evomesh_test_family(io evomesh_io)
evomesh_test_family(physics evomesh_physics)
add_subdirectory(architecture)
# The distributed layer under mpirun with 1, 2 and 4 ranks (--oversubscribe: the machine has 2 cores;
# --allow-run-as-root: CI runs as root).
if(EVOMESH_HAVE_MPI)
  add_executable(test_distributed distributed/distributed_test.cpp)
  target_link_libraries(test_distributed PRIVATE Catch2::Catch2 evomesh_distributed evomesh_io)
  target_compile_definitions(test_distributed PRIVATE EVOMESH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  foreach(np 1 2 4)
    add_test(NAME "distributed: the layer's tests on ${np} ranks"
             COMMAND ${EVOMESH_MPIEXEC} --allow-run-as-root --oversubscribe -np ${np} $<TARGET_FILE:test_distributed>)
  endforeach()
  if(TARGET evomesh)
    add_test(NAME "distributed: mpirun evomesh refine in 2D and 3D, adapt and move, the report, and failures on rank 0"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/distributed/cli_mpi_test.sh $<TARGET_FILE:evomesh> ${EVOMESH_MPIEXEC}
                     ${CMAKE_CURRENT_SOURCE_DIR}/data)
    add_test(NAME "distributed: mpirun evomesh refine and move to .pvtu, one piece per rank, opened by VTK's parallel reader and read back"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/distributed/pvtu_mpi_test.sh $<TARGET_FILE:evomesh> ${EVOMESH_MPIEXEC}
                     ${CMAKE_CURRENT_SOURCE_DIR}/data)
  endif()
endif()
if(TARGET evomesh)
  add_subdirectory(demos)
  add_subdirectory(notebooks)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()
# libFuzzer targets (clang only): scripts/fuzz.sh configures its own build with -DEVOMESH_FUZZ=ON.
if(EVOMESH_FUZZ)
  add_subdirectory(fuzz)
endif()
