# check_goldens(SUMMARY CASE): each reading of CASE in ${GOLDENS} (tests/apps/data/dem_goldens.json,
# made by scripts/dem_goldens.py: the value of the scene's own seed, the band from the seed
# scatter) must lie in its [low, high] band in the summary.json text SUMMARY.
function(check_goldens summary case)
  file(READ ${GOLDENS} goldens)
  string(JSON entry GET "${goldens}" ${case})
  string(JSON n LENGTH "${entry}")
  math(EXPR last "${n} - 1")
  foreach(i RANGE ${last})
    string(JSON field MEMBER "${entry}" ${i})
    if(field STREQUAL "scene")
      continue()
    endif()
    string(JSON low GET "${entry}" ${field} low)
    string(JSON high GET "${entry}" ${field} high)
    string(JSON got GET "${summary}" results ${field})
    if(NOT got GREATER_EQUAL low OR NOT got LESS_EQUAL high)
      message(FATAL_ERROR "${case}: ${field} = ${got}, outside its golden band [${low}, ${high}] "
                          "(tests/apps/data/dem_goldens.json; scripts/dem_goldens.py remakes it)")
    endif()
    message("${case}: ${field} = ${got} in its golden band [${low}, ${high}]")
  endforeach()
endfunction()
