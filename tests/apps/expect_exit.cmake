# Runs EXE with ARGS (a ;-list) and checks its exit code is CODE and that stdout+stderr match
# REGEX. Used by the cli.* tests, since CTest alone can only tell zero from non-zero.
string(REPLACE " " ";" _args "${ARGS}")
execute_process(COMMAND ${EXE} ${_args}
                RESULT_VARIABLE _code OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
if(NOT "${_code}" STREQUAL "${CODE}")
  message(FATAL_ERROR "exit code ${_code}, expected ${CODE}\nstdout: ${_out}\nstderr: ${_err}")
endif()
if(NOT "${_out}${_err}" MATCHES "${REGEX}")
  message(FATAL_ERROR "output does not match '${REGEX}'\nstdout: ${_out}\nstderr: ${_err}")
endif()
