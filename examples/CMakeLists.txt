# Examples get collo's warning flags (directory scope: only targets defined below here).
add_compile_options(${COLLO_WARNING_FLAGS})

add_subdirectory(cartpole)      # Kelly's cart-pole swing-up: build/examples/cartpole/cartpole
add_subdirectory(cartpendulum)  # n = 1..3 rods on a cart (collo/mechanics)
# docs/tutorial.md: one program per step, run by ctest (tutorial:*). Off in the sanitizer pass
# (scripts/sanitize.sh): their solves use the library paths the sanitized tests already run.
option(COLLO_BUILD_TUTORIAL "Build the tutorial's programs (examples/tutorial)" ON)
if(COLLO_BUILD_TUTORIAL)
  add_subdirectory(tutorial)
endif()
add_subdirectory(baleka)        # the Baleka II biped: build/examples/baleka/baleka
