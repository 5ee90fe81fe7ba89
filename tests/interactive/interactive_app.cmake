# Installs the built stvkc into a scratch prefix, builds examples/interactive against it (as
# tests/render/embed_example.cmake does for examples/embed) and runs the headless session check.
#   cmake -DBUILD_DIR=<stvkc build> -DSOURCE_DIR=<stvkc source> -DWORK=<scratch> -DPYTHON=<python3>
#         -P interactive_app.cmake
# Exit 77 (skipped) when the app's packages or an X server are missing, with the reason.
foreach(_v BUILD_DIR SOURCE_DIR WORK PYTHON)
  if(NOT ${_v})
    message(FATAL_ERROR "interactive_app.cmake: -D${_v}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK}")
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
endfunction()
run("install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${WORK}/prefix")
run("configure examples/interactive" "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/examples/interactive"
    -B "${WORK}/build" -G Ninja "-DCMAKE_PREFIX_PATH=${WORK}/prefix"
    "-DPython3_EXECUTABLE=${PYTHON}")
run("build examples/interactive" "${CMAKE_COMMAND}" --build "${WORK}/build" -j 2)
execute_process(COMMAND "${PYTHON}" "${SOURCE_DIR}/tests/interactive/check_interactive.py"
                        --app "${WORK}/build/interactive" --out "${WORK}/session"
                RESULT_VARIABLE rc)
if(rc EQUAL 77)
  # ctest reads the skip from the output (SKIP_REGULAR_EXPRESSION): a script's exit code is 0/1.
  message(STATUS "interactive_app: SKIPPED")
elseif(NOT rc EQUAL 0)
  message(FATAL_ERROR "the headless session check failed (${rc}); its output is above")
endif()
