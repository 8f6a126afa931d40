# Examples get collo's warning flags (directory scope: only targets defined below here).
add_compile_options(${COLLO_WARNING_FLAGS})

# Cart-pole swing-up (examples/cartpole, in progress). Built as build/examples/cartpole/cartpole.
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/cartpole/CMakeLists.txt")
  add_subdirectory(cartpole)
else()
  message(STATUS "collo: examples/cartpole not present yet, skipped")
endif()

# Swing-up of a chain of n = 1..3 rods on a cart, a Lagrangian model (collo/mechanics). Built as
# build/examples/cartpendulum/cartpendulum.
add_subdirectory(cartpendulum)
