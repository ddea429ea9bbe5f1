# Shared by the short soaks (check_soak.cmake, check_soak_3d.cmake): the report's "drift" object,
# read from the variable `report`, against the soak's bounds (scripts/soak_check.py's long form).
# read_soak_report(): `report` set to WORK/report.json, whose cycles list must hold CYCLES entries.
macro(read_soak_report)
  file(READ ${WORK}/report.json report)
  string(JSON n LENGTH "${report}" cycles)
  if(NOT n EQUAL CYCLES)
    message(FATAL_ERROR "the report has ${n} cycles, not ${CYCLES}")
  endif()
endmacro()
# bound(KEY OP LIMIT): drift.KEY <= or >= LIMIT, else a fatal error naming it.
function(bound key op limit)
  string(JSON value GET "${report}" drift ${key})
  if(op STREQUAL "<=" AND value GREATER limit OR op STREQUAL ">=" AND value LESS limit)
    message(FATAL_ERROR "drift: ${key} = ${value}, outside ${op} ${limit}")
  endif()
  message("drift: ${key} = ${value} (${op} ${limit})")
endfunction()
# Every mesh of the run valid.
function(require_valid_drift)
  string(JSON valid GET "${report}" drift valid)
  if(NOT valid)
    message(FATAL_ERROR "drift: an invalid mesh")
  endif()
endfunction()
