# Examples get collo's warning flags (directory scope: only targets defined below here).
add_compile_options(${COLLO_WARNING_FLAGS})

add_subdirectory(cartpole)      # Kelly's cart-pole swing-up: build/examples/cartpole/cartpole
add_subdirectory(cartpendulum)  # n = 1..3 rods on a cart (collo/mechanics)
add_subdirectory(tutorial)      # docs/tutorial.md: one program per step, run by ctest
add_subdirectory(baleka)        # the Baleka II biped: build/examples/baleka/baleka
