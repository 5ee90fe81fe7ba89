# The offline precompiler: one static library per stage, linked in the stage order of DESIGN.md,
# and the CLI on top. Each stage links only earlier stages, so the library graph has no back-edge.
#
# Headers are included as "<stage>/file.hpp". So that a later stage's header does not even
# compile in an earlier stage, a stage does not see generator/ itself: it sees an include root
# (in the build tree) that holds links to its own and the earlier stage folders only, and passes
# it on to the stages that link it. A stage with a folder but no target here is not seen at all.
set(STVKC_STAGES common mesh scene fem basis reduced model sim report cli)
set(_stvkc_seen)
foreach(_stage IN LISTS STVKC_STAGES)
  list(APPEND _stvkc_seen ${_stage})
  set(_root "${CMAKE_CURRENT_BINARY_DIR}/stage_include/${_stage}")
  file(MAKE_DIRECTORY "${_root}")
  foreach(_visible IN LISTS _stvkc_seen)
    file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}/${_visible}" "${_root}/${_visible}" SYMBOLIC)
  endforeach()
  set(STVKC_STAGE_INCLUDE_${_stage} "${_root}")
endforeach()

# stvkc_use_precompiled(<target>): precompiled.hpp, built once by stvkc_precompiled (its
# precompiled.cpp is empty, as MSVC's stdafx.cpp) with common's flags and reused by every later
# stage and the CLI, whose own definitions (tinyobjloader's, CHOLMOD's) stay out of the shared PCH.
# common, which does not use Eigen, is left without it.
function(stvkc_use_precompiled target)
  if(STVKC_PCH AND NOT target STREQUAL "stvkc_common")
    target_precompile_headers(${target} REUSE_FROM stvkc_precompiled)
  endif()
endfunction()

# stvkc_add_stage(<stage> [PUBLIC ...] [PRIVATE ...]): the library stvkc_<stage> from
# <stage>/*.cpp, with the stage's include root; the arguments go to target_link_libraries.
set(STVKC_STAGE_LIBRARIES)
function(stvkc_add_stage stage)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*.cpp)
  add_library(stvkc_${stage} STATIC ${_sources})
  target_include_directories(stvkc_${stage} PUBLIC
                             $<BUILD_INTERFACE:${STVKC_STAGE_INCLUDE_${stage}}>)
  target_link_libraries(stvkc_${stage} ${ARGN})
  stvkc_use_precompiled(stvkc_${stage})
  set(STVKC_STAGE_LIBRARIES ${STVKC_STAGE_LIBRARIES} stvkc_${stage} PARENT_SCOPE)
endfunction()

stvkc_add_stage(common PUBLIC fmt::fmt)
# The settings schema (docs/schema.md): schema/settings.toml becomes schema/settings.hpp here, at
# configure time, so every reader compiles against the file as it is; a change re-configures.
# The runtime's header is committed (the runtime is a plain folder of headers that apps and
# `stvkc report` include without this build), and configuring refuses a stale one.
set(_stvkc_schema_include "${CMAKE_CURRENT_BINARY_DIR}/schema_include")
execute_process(
  COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/schema/gen_schema.py"
          --cxx "${_stvkc_schema_include}/schema/settings.hpp"
          --check-runtime "${PROJECT_SOURCE_DIR}/runtime/stvk/settings_schema.hpp"
  RESULT_VARIABLE _stvkc_schema_rc ERROR_VARIABLE _stvkc_schema_err OUTPUT_QUIET)
if(NOT _stvkc_schema_rc EQUAL 0)
  message(FATAL_ERROR "${_stvkc_schema_err}")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             "${PROJECT_SOURCE_DIR}/schema/settings.toml" "${PROJECT_SOURCE_DIR}/schema/gen_schema.py"
             "${CMAKE_CURRENT_SOURCE_DIR}/render/stvkc_render/schema.py")
target_include_directories(stvkc_common PUBLIC $<BUILD_INTERFACE:${_stvkc_schema_include}>)
# Companions found at run time (common/tool_paths.cpp): the renderer runs on the interpreter that
# has Jinja2 (scripts/build.sh picks it); `stvkc report` compiles generated code with this
# compiler against the runtime and Eigen. Only paths: common itself does not use Eigen.
get_target_property(_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
list(GET _eigen_include 0 _eigen_include)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/common/tool_paths.cpp PROPERTIES
  COMPILE_DEFINITIONS "STVKC_PYTHON=\"${Python3_EXECUTABLE}\";STVKC_RENDER_SCRIPT=\"${CMAKE_CURRENT_SOURCE_DIR}/render\";STVKC_RUNTIME_INCLUDE=\"${PROJECT_SOURCE_DIR}/runtime\";STVKC_EIGEN_INCLUDE=\"${_eigen_include}\";STVKC_CXX=\"${CMAKE_CXX_COMPILER}\";STVKC_SOLVER_DRIVER=\"${CMAKE_CURRENT_SOURCE_DIR}/report_driver/solver_driver.cpp\"")
target_compile_definitions(stvkc_common PUBLIC STVKC_VERSION="${PROJECT_VERSION}")
# The macros a model may not be named after (LONG_MAX, ENOENT, M_E, EIGEN_PI, ...), listed at
# build time by the compiler itself after the standard headers, Eigen and the runtime
# (common/list_macro_names.py), into the build tree; common/cxx_name.hpp includes the list.
set(_stvkc_names_include "${CMAKE_CURRENT_BINARY_DIR}/names_include")
set(_stvkc_macro_names "${_stvkc_names_include}/common/cxx_macro_names.inc")
file(GLOB _stvkc_runtime_headers CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/runtime/stvk/*.hpp")
add_custom_command(
  OUTPUT "${_stvkc_macro_names}"
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/common/list_macro_names.py"
          --cxx "${CMAKE_CXX_COMPILER}" --eigen "${_eigen_include}"
          --runtime "${PROJECT_SOURCE_DIR}/runtime" -o "${_stvkc_macro_names}"
  DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/common/list_macro_names.py" ${_stvkc_runtime_headers}
  COMMENT "Listing the macros of the standard headers, Eigen and the runtime"
  VERBATIM)
add_custom_target(stvkc_macro_names DEPENDS "${_stvkc_macro_names}")
add_dependencies(stvkc_common stvkc_macro_names)
target_include_directories(stvkc_common PUBLIC $<BUILD_INTERFACE:${_stvkc_names_include}>)

if(STVKC_PCH)
  add_library(stvkc_precompiled STATIC ${CMAKE_CURRENT_SOURCE_DIR}/precompiled.cpp)
  target_link_libraries(stvkc_precompiled PRIVATE stvkc_common Eigen3::Eigen)
  target_precompile_headers(stvkc_precompiled PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/precompiled.hpp)
endif()
# The double-precision build of tinyobjloader: render vertices round-trip as the mesh's do.
stvkc_add_stage(mesh PUBLIC stvkc_common Eigen3::Eigen PRIVATE tinyobjloader::tinyobjloader_double)
stvkc_add_stage(scene PUBLIC stvkc_mesh Eigen3::Eigen PRIVATE tomlplusplus::tomlplusplus)
# fem takes the boundary surface of tetrahedra from the runtime (stvk/surface.hpp), so that
# tractions act on the faces an app draws.
stvkc_add_stage(fem PUBLIC stvkc_scene Eigen3::Eigen stvk_runtime)
if(STVKC_HAVE_CHOLMOD)
  # Only sparse_spd_factor.cpp includes cholmod.h; the other stages see SparseSpdFactor.
  target_include_directories(stvkc_fem PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_compile_definitions(stvkc_fem PRIVATE STVKC_HAVE_CHOLMOD)
  target_link_libraries(stvkc_fem PRIVATE ${CHOLMOD_LIBRARY} ${CMAKE_DL_LIBS})
endif()
stvkc_add_stage(basis PUBLIC stvkc_fem Eigen3::Eigen PRIVATE Spectra::Spectra)
# reduced's evaluators take the runtime's settings (stvk/settings.hpp) in their headers.
stvkc_add_stage(reduced PUBLIC stvkc_basis Eigen3::Eigen stvk_runtime)
stvkc_add_stage(model PUBLIC stvkc_reduced PRIVATE nlohmann_json::nlohmann_json)
stvkc_add_stage(sim PUBLIC stvkc_reduced Eigen3::Eigen)
stvkc_add_stage(report PUBLIC stvkc_reduced Eigen3::Eigen PRIVATE stvkc_sim stvkc_model)

# Tests, benchmarks and fuzz targets may use every stage.
add_library(stvkc_core INTERFACE)
target_link_libraries(stvkc_core INTERFACE ${STVKC_STAGE_LIBRARIES})
# For fuzz/ (instrumenting every stage) and the layering test (the order).
set(STVKC_STAGE_LIBRARIES ${STVKC_STAGE_LIBRARIES} PARENT_SCOPE)
set(STVKC_STAGES ${STVKC_STAGES} PARENT_SCOPE)

file(GLOB STVKC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(stvkc ${STVKC_CLI_SOURCES})
target_include_directories(stvkc PRIVATE ${STVKC_STAGE_INCLUDE_cli})
target_link_libraries(stvkc PRIVATE stvkc_report stvkc_sim stvkc_model stvkc_basis CLI11::CLI11)
stvkc_use_precompiled(stvkc)

set_target_properties(stvkc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
