# The Python module `evomesh` (pybind11): python/evomesh/__init__.py over the compiled _evomesh,
# which links the command's library (apps/in_place.h runs the commands on meshes in memory). In the
# build tree the package is build/python/evomesh (PYTHONPATH=build/python); `cmake --install`
# puts it into PREFIX/lib/python3.X/dist-packages (EVOMESH_PYTHON_DIR, relative to the prefix or
# absolute, to choose another place).
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
set(EVOMESH_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the interpreter the module is built for")
pybind11_add_module(_evomesh evomesh_module.cpp)
target_link_libraries(_evomesh PRIVATE evomesh_cli)
set(EVOMESH_PYTHON_PACKAGE ${CMAKE_BINARY_DIR}/python/evomesh)
set_target_properties(_evomesh PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${EVOMESH_PYTHON_PACKAGE})
# The pure-Python half, copied beside the extension whenever it changes (a build step of its own, so
# that editing __init__.py alone is enough).
add_custom_command(OUTPUT ${EVOMESH_PYTHON_PACKAGE}/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/evomesh/__init__.py ${EVOMESH_PYTHON_PACKAGE}/__init__.py
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/evomesh/__init__.py)
add_custom_target(evomesh_python_sources ALL DEPENDS ${EVOMESH_PYTHON_PACKAGE}/__init__.py)
add_dependencies(_evomesh evomesh_python_sources)
# Installed under the prefix, where this interpreter looks: PREFIX/lib/python3.X/dist-packages on
# Debian (/usr/local/lib/... for the default prefix), site-packages elsewhere.
if(NOT EVOMESH_PYTHON_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
    "import sys; v = '%d.%d' % sys.version_info[:2]; print(('lib/python%s/dist-packages' if any(p.endswith('dist-packages') for p in sys.path) else 'lib/python%s/site-packages') % v)"
    OUTPUT_VARIABLE EVOMESH_PYTHON_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
install(TARGETS _evomesh LIBRARY DESTINATION ${EVOMESH_PYTHON_DIR}/evomesh)
install(FILES evomesh/__init__.py DESTINATION ${EVOMESH_PYTHON_DIR}/evomesh)
if(EVOMESH_BUILD_TESTS)
  add_test(NAME "python: pytest" COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties("python: pytest" PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;EVOMESH_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data;EVOMESH_COMMAND=$<TARGET_FILE:evomesh>")
endif()
