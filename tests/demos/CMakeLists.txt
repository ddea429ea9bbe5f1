# The demos' figures from the paper, checked from their report.json (CMake's string(JSON)).
add_test(NAME "demos: cylinder-channel follows the vortices"
         COMMAND ${CMAKE_COMMAND} -DEVOMESH=$<TARGET_FILE:evomesh> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cylinder-channel
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cylinder_channel.cmake)
add_test(NAME "demos: disk-in-duct, 7 cycles with each scheme"
         COMMAND ${CMAKE_COMMAND} -DEVOMESH=$<TARGET_FILE:evomesh> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/disk-in-duct
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_disk_in_duct.cmake)
add_test(NAME "demos: sphere-in-box, 5 cycles of the 3D cycle"
         COMMAND ${CMAKE_COMMAND} -DEVOMESH=$<TARGET_FILE:evomesh> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sphere-in-box
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_sphere_in_box.cmake)
add_test(NAME "demos: no drift: rotating-ellipse 30 cycles, disk-in-duct 7"
         COMMAND ${CMAKE_COMMAND} -DEVOMESH=$<TARGET_FILE:evomesh> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/no-drift
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_drift.cmake)
add_test(NAME "demos: endurance: rotating-ellipse 300 cycles back and forth within the soak's bounds"
         COMMAND ${CMAKE_COMMAND} -DEVOMESH=$<TARGET_FILE:evomesh> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/soak -DCYCLES=300
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_soak.cmake)
add_test(NAME "demos: endurance: sphere-in-box 50 cycles there and back within the soak's bounds (3D)"
         COMMAND ${CMAKE_COMMAND} -DEVOMESH=$<TARGET_FILE:evomesh> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/soak3d -DCYCLES=50
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_soak_3d.cmake)
