# cmake -DROOT=DIR -P check_test_names.cmake: no Catch2 test case under tests/ has a ';' in its name.
# catch_discover_tests registers a CTest test per test case under its name, and CMake splits a name
# at ';' into list items: such a test case became several CTest entries that matched nothing and
# passed without running (19 of them did, until the names were changed).
cmake_minimum_required(VERSION 3.20)
file(GLOB_RECURSE sources RELATIVE ${ROOT} ${ROOT}/tests/*.cpp)
set(failed FALSE)
foreach(source IN LISTS sources)
  file(STRINGS ${ROOT}/${source} hits REGEX "TEST_CASE\\(\"[^\"]*;")
  if(hits)
    message(SEND_ERROR "${source}: a TEST_CASE name holds ';' (CTest would split it and run nothing): use ','")
    set(failed TRUE)
  endif()
endforeach()
if(failed)
  message(FATAL_ERROR "test names with ';' found")
endif()
