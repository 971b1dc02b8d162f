# Warning flags for rocklab's own targets (not for third-party headers, which come in as SYSTEM).
function(rocklab_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  # GCC 12 reports -Wrestrict false positives inside std::string assignment at -O3
  # (GCC PR 105329, 105651), so that one warning is off there.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(ROCKLAB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
