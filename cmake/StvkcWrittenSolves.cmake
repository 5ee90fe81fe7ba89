# stvkc_written_solves(<target> COMMENT <what for> SIZES <r>...): a static library of the
# written-out solve of templates/solve.j2 at the given r, both scalars, rendered without a model
# (tests/render/render_solves.py) and compiled like a model's .cpp (the kernel options, no Eigen);
# it puts written_solves.hpp on its users' include path. For stvkc_tests and bench_solve.
include_guard(GLOBAL)

function(stvkc_written_solves target)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "COMMENT" "SIZES")
  set(_dir ${CMAKE_CURRENT_BINARY_DIR}/${target})
  add_custom_command(
    OUTPUT ${_dir}/written_solves.cpp ${_dir}/written_solves.hpp
    COMMAND ${STVKC_PYTHON} ${PROJECT_SOURCE_DIR}/tests/render/render_solves.py -o ${_dir}
            --sizes ${ARG_SIZES}
    DEPENDS ${PROJECT_SOURCE_DIR}/tests/render/render_solves.py
            ${PROJECT_SOURCE_DIR}/templates/solve.j2
            ${PROJECT_SOURCE_DIR}/generator/render/stvkc_render/solve.py
    COMMENT "render_solves: templates/solve.j2 for ${ARG_COMMENT}"
    VERBATIM)
  add_library(${target} STATIC ${_dir}/written_solves.cpp)
  target_include_directories(${target} PUBLIC ${_dir})
  target_link_libraries(${target} PRIVATE stvkc::kernels)
  target_compile_options(${target} PRIVATE ${STVKC_KERNEL_OPTIONS})
endfunction()
