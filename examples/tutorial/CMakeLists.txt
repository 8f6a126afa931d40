# The tutorial's programs (docs/tutorial.md): each step is one program, built here and run by
# ctest as "tutorial:<program>". A program checks its own result against mathematics that does
# not come from collo and exits non-zero, naming what it expected, when a check fails; the test
# (check_page.py) also holds the page to the program: the output it shows is what the program
# prints, and the code it shows is the program's.
if(NOT TARGET collo::ipopt OR NOT TARGET collo::nlopt)
  message(STATUS "collo: tutorial programs not built (they solve with Ipopt and NLopt)")
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)

set(COLLO_TUTORIAL_STEPS step1_swing_up step2_minimum_time step3_accuracy step4_acrobot
  step5_constraints step6_hopper step7_restarts step8_solvers)
set(targets "")
foreach(step IN LISTS COLLO_TUTORIAL_STEPS)
  list(APPEND targets tutorial_${step})
  add_executable(tutorial_${step} ${step}.cpp)
  target_link_libraries(tutorial_${step} PRIVATE collo::collo collo::ipopt collo::nlopt)
  if(Python3_Interpreter_FOUND)
    add_test(NAME tutorial:${step}
      COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_page.py
        --program $<TARGET_FILE:tutorial_${step}> --source ${CMAKE_CURRENT_SOURCE_DIR}/${step}.cpp
        --step ${step} --page ${PROJECT_SOURCE_DIR}/docs/tutorial.md
        --page ${PROJECT_SOURCE_DIR}/README.md)
  else()
    add_test(NAME tutorial:${step} COMMAND tutorial_${step})
  endif()
  set_tests_properties(tutorial:${step} PROPERTIES LABELS tutorial)
endforeach()
# All of them: cmake --build build --target tutorial
add_custom_target(tutorial DEPENDS ${targets})
