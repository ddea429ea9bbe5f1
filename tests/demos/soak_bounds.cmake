# Shared by the short soaks (check_soak.cmake, check_soak_3d.cmake): the report's "drift" object,
# read from the variable `report`, against the soak's bounds (scripts/soak_check.py's long form).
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
