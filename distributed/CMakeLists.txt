# The distributed layer (issue: MPI with METIS): partitioning (METIS, serial), the distributed mesh
# and its migration (MPI), the ParMmg-style distributed adaptation. Built only when CMake finds MPI
# and METIS (the top level says so when it does not).
add_library(evomesh_partition partition.cpp)
target_include_directories(evomesh_partition PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(evomesh_partition PRIVATE ${METIS_INCLUDE_DIR})
target_link_libraries(evomesh_partition PUBLIC evomesh_common PRIVATE ${METIS_LIBRARY})

add_library(evomesh_distributed communicator.cpp distributed_mesh.cpp distributed_adaptation.cpp interface_exchange.cpp
            distributed_cycle.cpp distributed_move.cpp interface_split.cpp)
target_link_libraries(evomesh_distributed PUBLIC evomesh_partition evomesh_core2d evomesh_core3d MPI::MPI_CXX)
