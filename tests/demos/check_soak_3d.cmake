# The 3D endurance soak's short run (issue 24; scripts/soak.sh's `sphere` case runs 1,000 cycles):
# the sphere in its box moved 0.1 per cycle, back and forth every 25 cycles, CYCLES cycles (default
# 50: there and back) with --frames none, within the soak's bounds against its first cycle: the
# element count within 10%, the minimum dihedral at most 2 degrees below the first cycle's or the
# sliver removal's floor of 10 degrees (scripts/soak_check.py: 8 degrees, as every first cycle here
# is above 10), the sphere's volume within 1e-3 relative, on average over the cycles at least 90% of
# the edges within [0.7, 1.4] of rho (the smoothing to rho, core3d/size_smoothing.h: 94% here, 85%
# without it), the resident set flat within 5%, every mesh valid, the sphere's vertices on the
# exact sphere moved by the net shift (1e-9).
if(NOT CYCLES)
  set(CYCLES 50)
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${EVOMESH} demo sphere-in-box --cycles ${CYCLES} --shift 0.1 --back-and-forth 25 --frames none
                        --report ${WORK}/report.json --quiet
                RESULT_VARIABLE rc WORKING_DIRECTORY ${WORK})
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "demo sphere-in-box --cycles ${CYCLES} --frames none exited ${rc}")
endif()
include(${CMAKE_CURRENT_LIST_DIR}/soak_bounds.cmake)
read_soak_report()
require_valid_drift()
bound(elements_change "<=" 0.10)
bound(min_dihedral_first ">=" 10.0)
bound(min_dihedral_lowest ">=" 8.0)
bound(body_measure_drift "<=" 0.001)
bound(size_ratio_share_mean ">=" 0.90)
bound(rss_growth "<=" 0.05)
bound(boundary_distance_max "<=" 1e-9)
