# Installs the built stvkc into a scratch prefix, then configures, builds and runs examples/embed
# against it: find_package(stvkc) + stvk_add_model work outside the source tree.
#   cmake -DBUILD_DIR=<stvkc build> -DSOURCE_DIR=<stvkc source> -DWORK=<scratch> -DPYTHON=<python3>
#         -P embed_example.cmake
include("${CMAKE_CURRENT_LIST_DIR}/../cmake/standalone_example.cmake")
stvkc_build_example(embed_example.cmake embed 1)
run("run embed" "${WORK}/build/embed")
message(STATUS "embed output:\n${out}")
# 41 rows (t = 0, 0.05, ..., 2.0); the tip sags under gravity and the tip load.
string(REGEX MATCHALL "\n +[0-9]+\\.[0-9]+ +[-+0-9.e]+ +[-+0-9.e]+ +[0-9]+" rows "\n${out}")
list(LENGTH rows n)
if(NOT n EQUAL 41)
  message(FATAL_ERROR "expected 41 rows of tip displacement, got ${n}")
endif()
string(REGEX MATCH "\n +0\\.500 +[-+0-9.e]+ +([-+0-9.e]+)" _ "\n${out}")
if(NOT CMAKE_MATCH_1 MATCHES "^-")
  message(FATAL_ERROR "the tip should sag at t = 0.5 s (u_y < 0), got u_y = ${CMAKE_MATCH_1}")
endif()
# The installed generated code names the scene relative to the app, never an absolute path.
file(GLOB hpp "${WORK}/build/cantilever_model/cantilever.hpp")
file(READ "${hpp}" text)
string(FIND "${text}" "${WORK}" at)
if(NOT at EQUAL -1)
  message(FATAL_ERROR "${hpp} contains an absolute path")
endif()
