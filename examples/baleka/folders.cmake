# The folders of examples/baleka's headers, by role (docs/baleka.md, "The code"): each is an
# include directory, so that a header names another by its file name wherever either lives.
# Included by examples/baleka/CMakeLists.txt, and by fuzz/ (built without the examples).
set(BALEKA_INCLUDE_DIRS
    ${CMAKE_CURRENT_LIST_DIR}/robot ${CMAKE_CURRENT_LIST_DIR}/problem
    ${CMAKE_CURRENT_LIST_DIR}/recipes ${CMAKE_CURRENT_LIST_DIR}/studies
    ${CMAKE_CURRENT_LIST_DIR}/report)
