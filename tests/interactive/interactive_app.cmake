# Installs the built stvkc into a scratch prefix, builds examples/interactive against it (as
# tests/render/embed_example.cmake does for examples/embed) and runs the headless session check.
#   cmake -DBUILD_DIR=<stvkc build> -DSOURCE_DIR=<stvkc source> -DWORK=<scratch> -DPYTHON=<python3>
#         -P interactive_app.cmake
# Skipped, with the reason, only where no X server can be started; a missing package is a
# failure (scripts/setup.sh installs them).
include("${CMAKE_CURRENT_LIST_DIR}/../cmake/standalone_example.cmake")
stvkc_build_example(interactive_app.cmake interactive 2)
execute_process(COMMAND "${PYTHON}" "${SOURCE_DIR}/tests/interactive/check_interactive.py"
                        --app "${WORK}/build/interactive" --out "${WORK}/session"
                RESULT_VARIABLE rc)
if(rc EQUAL 77)
  # ctest reads the skip from the output (SKIP_REGULAR_EXPRESSION): a script's exit code is 0/1.
  message(STATUS "interactive_app: SKIPPED")
elseif(NOT rc EQUAL 0)
  message(FATAL_ERROR "the headless session check failed (${rc}); its output is above")
endif()
