# The tutorial's programs (docs/tutorial.md): each step is one program, built here and run by
# ctest as "tutorial:<program>". A program checks its own result against mathematics that does
# not come from collo and exits non-zero, naming what it expected, when the check fails.
if(NOT TARGET collo::ipopt)
  message(STATUS "collo: tutorial programs not built (they solve with Ipopt)")
  return()
endif()

set(COLLO_TUTORIAL_STEPS step1_swing_up step2_minimum_time step3_accuracy step4_acrobot step5_constraints step6_hopper step7_restarts step8_solvers)
set(targets "")
foreach(step IN LISTS COLLO_TUTORIAL_STEPS)
  list(APPEND targets tutorial_${step})
  add_executable(tutorial_${step} ${step}.cpp)
  target_link_libraries(tutorial_${step} PRIVATE collo::collo collo::ipopt
    $<TARGET_NAME_IF_EXISTS:collo::nlopt>)
  add_test(NAME tutorial:${step} COMMAND tutorial_${step})
  set_tests_properties(tutorial:${step} PROPERTIES LABELS tutorial)
endforeach()
# One target for all of them: cmake --build build --target tutorial
add_custom_target(tutorial DEPENDS ${targets})
