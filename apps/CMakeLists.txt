# The evomesh command: parse arguments, fill options, call the libraries, write files.
file(GLOB EVOMESH_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(evomesh ${EVOMESH_APP_SOURCES})
target_link_libraries(evomesh PRIVATE evomesh_demos evomesh_core3d evomesh_core2d)
install(TARGETS evomesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
