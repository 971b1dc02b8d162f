# Warning flags for rocklab's own targets (not for third-party headers, which come in as SYSTEM).
function(rocklab_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(ROCKLAB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
