# No drift in the dynamic cycle (rho from the boundary taken once and carried with it, the boundary
# coarsened back to rho, two settling rounds per cycle): the rotating ellipse turned 90 degrees in
# 30 cycles and disk-in-duct after 7 cycles (the disk moved from x = 1 to 4.5) keep their walls'
# and their bodies' boundary edges within 10% of the initial, their triangle counts within 10% of
# the first cycle's (the soak's drift, README Endurance: the first cycle settles the mesher's mesh
# to the cycle's rules, the ellipse's 2381 triangles to 2177). (Meshed from scratch with the disk at
# 4.5 the duct has 1413 triangles, at 1: 1357.)
function(check_within report key tag percent label)
  if(tag STREQUAL "")
    string(JSON a GET "${report}" cycles 0 ${key})
    string(JSON b GET "${report}" final ${key})
  else()
    string(JSON a GET "${report}" initial ${key} ${tag})
    string(JSON b GET "${report}" final ${key} ${tag})
  endif()
  math(EXPR low "${a} * (100 - ${percent})")
  math(EXPR high "${a} * (100 + ${percent})")
  math(EXPR b100 "${b} * 100")
  if(b100 LESS low OR b100 GREATER high)
    message(FATAL_ERROR "${label}: ${a} -> ${b}, more than ${percent}% apart")
  endif()
  message("${label}: ${a} -> ${b}")
endfunction()

file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${EVOMESH} demo rotating-ellipse --cycles 30 --angle 3 --out ${WORK}/ellipse --quiet RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "demo rotating-ellipse --cycles 30 --angle 3 exited ${rc}")
endif()
file(READ ${WORK}/ellipse/report.json report)
check_within("${report}" elements "" 10 "rotating-ellipse triangles")
check_within("${report}" tags 3 10 "rotating-ellipse wall edges")
check_within("${report}" tags 4 10 "rotating-ellipse body edges")

execute_process(COMMAND ${EVOMESH} demo disk-in-duct --out ${WORK}/duct --quiet RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "demo disk-in-duct exited ${rc}")
endif()
file(READ ${WORK}/duct/report.json report)
check_within("${report}" elements "" 10 "disk-in-duct triangles")
check_within("${report}" tags 3 10 "disk-in-duct wall edges")
check_within("${report}" tags 4 10 "disk-in-duct body edges")
