# Rock mechanics that more than one module reads by one definition: the readings of a
# compression curve (moduli, Poisson's ratio, crack initiation and damage).
add_library(rocklab_rock
  uct_curve.cpp
)
target_link_libraries(rocklab_rock PUBLIC rocklab_core PRIVATE fmt::fmt)
rocklab_warnings(rocklab_rock)
