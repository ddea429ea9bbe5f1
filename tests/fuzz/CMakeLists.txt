# libFuzzer targets for the file readers and for structurally mutated meshes through info, refine
# and move (fuzz_structure.cpp): configured only with clang and -DEVOMESH_FUZZ=ON (as
# scripts/fuzz.sh does, in its own build directory); never part of the normal build or of CTest.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "EVOMESH_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++): libFuzzer is part of clang")
endif()

set(EVOMESH_FUZZ_SANITIZERS address,undefined)
# The readers live in the libraries: instrument them too (coverage for libFuzzer, checks for ASan/UBSan).
foreach(library evomesh_common evomesh_io evomesh_core2d evomesh_core3d)
  target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link,${EVOMESH_FUZZ_SANITIZERS} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
endforeach()

foreach(format gmsh vtu medit boundary structure)
  add_executable(fuzz_${format} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${format}.cpp)
  target_include_directories(fuzz_${format} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_${format} PRIVATE evomesh_core3d evomesh_core2d)
  target_compile_options(fuzz_${format} PRIVATE -fsanitize=fuzzer,${EVOMESH_FUZZ_SANITIZERS} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer,${EVOMESH_FUZZ_SANITIZERS})
endforeach()
