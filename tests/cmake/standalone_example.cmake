# Shared by the tests that build an example app against an installed stvkc (embed_example.cmake,
# interactive_app.cmake, depfile_rebuild.cmake): the argument check, a `run` that stops with the
# command's output on failure, the install into the scratch folder WORK, and install + configure
# + build of examples/<example> there.
#   include(standalone_example.cmake); stvkc_build_example(<script> <example> <jobs>)
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

# The argument check, then the built stvkc installed into WORK/prefix (WORK emptied first).
function(stvkc_install_scratch script)
  foreach(_v BUILD_DIR SOURCE_DIR WORK PYTHON)
    if(NOT ${_v})
      message(FATAL_ERROR "${script}: -D${_v}=... is required")
    endif()
  endforeach()
  file(REMOVE_RECURSE "${WORK}")
  run("install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${WORK}/prefix")
endfunction()

function(stvkc_build_example script example jobs)
  stvkc_install_scratch(${script})
  run("configure examples/${example}" "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/examples/${example}"
      -B "${WORK}/build" -G Ninja "-DCMAKE_PREFIX_PATH=${WORK}/prefix"
      "-DPython3_EXECUTABLE=${PYTHON}")
  run("build examples/${example}" "${CMAKE_COMMAND}" --build "${WORK}/build" -j ${jobs})
endfunction()
