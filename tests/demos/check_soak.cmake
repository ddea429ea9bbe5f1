# The endurance soak's short run (issue 24; scripts/soak.sh runs the long ones): the rotating ellipse
# turned 15 degrees per cycle, back and forth every 12 cycles (half a turn each way), CYCLES cycles
# (default 300) with --frames none, within the soak's bounds against its first cycle: the element
# count within 10%, the minimum angle at most 1 degree lower, the ellipse's area within 1e-3
# relative, on average over the cycles at least 90% of the edges within [0.7, 1.4] of rho (a single
# cycle dips to 88%, the mesh as meshed has 90.2%: a fluctuation, not a drift), the resident set
# flat within 5% (its largest after the first tenth of the run over its largest within it), every
# mesh valid; and the ellipse's boundary within 1e-3 of the exact ellipse turned by the net angle.
if(NOT CYCLES)
  set(CYCLES 300)
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${EVOMESH} demo rotating-ellipse --cycles ${CYCLES} --angle 15 --back-and-forth 12 --frames none
                        --report ${WORK}/report.json --quiet
                RESULT_VARIABLE rc WORKING_DIRECTORY ${WORK})
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "demo rotating-ellipse --cycles ${CYCLES} --frames none exited ${rc}")
endif()
file(GLOB written RELATIVE ${WORK} ${WORK}/*)
if(NOT written STREQUAL "report.json")
  message(FATAL_ERROR "--frames none wrote more than the report: ${written}")
endif()
include(${CMAKE_CURRENT_LIST_DIR}/soak_bounds.cmake)
read_soak_report()
string(JSON keys LENGTH "${report}" cycles 0)
if(keys GREATER 20)
  message(FATAL_ERROR "a long run's cycle entries should be compact: ${keys} keys")
endif()
require_valid_drift()
bound(elements_change "<=" 0.10)
bound(min_angle_drop "<=" 1.0)
bound(body_measure_drift "<=" 0.001)
bound(size_ratio_share_mean ">=" 0.90)
bound(rss_growth "<=" 0.05)
bound(boundary_distance_max "<=" 0.001)
