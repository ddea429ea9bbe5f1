# The teaching notebooks, executed headless (nbconvert --execute) on copies in the build folder. They
# use the Python module `evomesh` (no subprocess): PYTHONPATH points at the package the target
# _evomesh builds, ${CMAKE_BINARY_DIR}/python/evomesh (python/CMakeLists.txt), which a plain build
# (`ninja`, `./run build`) makes before ctest runs. A cell that raises (every notebook ends with asserts
# on the paper's claims) makes nbconvert exit non-zero and the test fail. Every NN-*.ipynb in notebooks/
# is picked up (01-05 in 2D, 06-three-dimensions in 3D); EVOMESH_DATA points at tests/data for the files
# a notebook reads (06: core3d/box_slivers.msh).
# Needs Debian's jupyter-nbconvert python3-nbformat python3-ipykernel python3-matplotlib python3-numpy
# python3-meshio; without jupyter-nbconvert, or without the module (EVOMESH_BUILD_PYTHON off), the tests
# are skipped with a message.
find_program(EVOMESH_JUPYTER_NBCONVERT NAMES jupyter-nbconvert PATHS /usr/bin NO_DEFAULT_PATH)
find_program(EVOMESH_JUPYTER_NBCONVERT NAMES jupyter-nbconvert)
if(NOT EVOMESH_JUPYTER_NBCONVERT)
  message(STATUS "notebooks: jupyter-nbconvert not found, the notebook tests are skipped "
                 "(apt-get install jupyter-nbconvert python3-nbformat python3-ipykernel python3-matplotlib python3-numpy python3-meshio)")
  return()
endif()
if(NOT TARGET _evomesh)
  message(STATUS "notebooks: the Python module is not built (EVOMESH_BUILD_PYTHON, pybind11-dev), the notebook tests are skipped")
  return()
endif()
message(STATUS "notebooks: testing with ${EVOMESH_JUPYTER_NBCONVERT}")

get_filename_component(src ${CMAKE_CURRENT_SOURCE_DIR}/../../notebooks ABSOLUTE)
get_filename_component(data ${CMAKE_CURRENT_SOURCE_DIR}/../data ABSOLUTE)   # 06 reads core3d/box_slivers.msh
set(work ${CMAKE_CURRENT_BINARY_DIR})
configure_file(${src}/evomesh_helper.py ${work}/evomesh_helper.py COPYONLY)
file(GLOB notebooks CONFIGURE_DEPENDS ${src}/[0-9][0-9]-*.ipynb)
foreach(nb ${notebooks})
  get_filename_component(name ${nb} NAME)
  get_filename_component(stem ${nb} NAME_WE)
  configure_file(${nb} ${work}/${name} COPYONLY)
  add_test(NAME "notebooks: ${stem}"
           COMMAND ${CMAKE_COMMAND} -E env
                   PYTHONPATH=${CMAKE_BINARY_DIR}/python
                   EVOMESH_NB_WORK=${work}/work
                   EVOMESH_DATA=${data}
                   MPLBACKEND=agg
                   MPLCONFIGDIR=${work}/mplconfig
                   PYDEVD_DISABLE_FILE_VALIDATION=1
                   PYTHONDONTWRITEBYTECODE=1
                   "PATH=/usr/bin:$ENV{PATH}"
                   ${EVOMESH_JUPYTER_NBCONVERT} --to notebook --execute
                   --ExecutePreprocessor.kernel_name=python3 --ExecutePreprocessor.timeout=600
                   ${work}/${name} --output-dir ${work}/executed
           WORKING_DIRECTORY ${work})
  set_tests_properties("notebooks: ${stem}" PROPERTIES TIMEOUT 600 LABELS notebooks)
endforeach()
