# evomesh_demos: the paper's demonstrations defined once (meshes, motions, estimators, options), for
# the command, the viewer and the notebooks. It uses the cores; they never know it.
add_library(evomesh_demos demos.cpp)
target_link_libraries(evomesh_demos PUBLIC evomesh_core2d evomesh_core3d)
