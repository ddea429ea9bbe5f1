# The interactive viewer: GLFW, Dear ImGui (Debian's libimgui-dev with its glfw and opengl3
# backends), OpenGL 3.3 core without a loader. The only code of the project that links GL.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED)

# The logic, testable without a window: stepping, colouring, the event history, camera, script.
# A file's actions are the command's (viewer/actions.h): its option tables, its size options and its
# reading and writing of meshes come from the command's library, evomesh_cli (as for the Python module).
if(NOT TARGET evomesh_cli)
  message(WARNING "the viewer needs the command's library (EVOMESH_BUILD_APPS=ON): the viewer is not built")
  return()
endif()
add_library(evomesh_viewer_logic STATIC actions.cpp app.cpp batch.cpp camera.cpp drivers.cpp layout.cpp runs.cpp scene3d.cpp step_script.cpp)
target_include_directories(evomesh_viewer_logic PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evomesh_viewer_logic PUBLIC evomesh_cli evomesh_demos evomesh_core2d evomesh_core3d)

add_executable(evomesh-viewer main.cpp renderer.cpp ui.cpp)
target_link_libraries(evomesh-viewer PRIVATE evomesh_viewer_logic PkgConfig::IMGUI glfw OpenGL::GL ${CMAKE_DL_LIBS})
install(TARGETS evomesh-viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(EVOMESH_BUILD_TESTS AND EXISTS ${PROJECT_SOURCE_DIR}/tests/viewer/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/viewer ${CMAKE_BINARY_DIR}/tests/viewer)
endif()
