# stvk_add_model: a scene (or a model file) in, a library of generated C++ out.
#
#   stvk_add_model(<target> SCENE <scene.toml> [FORM <form>] [SCALAR <scalar>] [SIZE <r>]
#                  [NAME <name>] [C4_LAYOUT <layout>])
#   stvk_add_model(<target> MODEL <model.json> [FORM ...] [SCALAR ...] [SIZE <r>] [NAME <name>])
#
# At build time `stvkc precompute <scene> -o <bindir>/<target>/<name>.json` writes the model file
# (with MODEL, a saved model is used as it is, or cut to SIZE coordinates), then the renderer writes
# <name>.hpp (and <name>.cpp for the table form or an embedded mesh) into <bindir>/<target>/. Both
# steps re-run when their inputs change: the scene and every file the precompute read (its
# depfile: the mesh, a .ele, .veg includes, .bou files, a basis file), the templates, the
# renderer. <target> is a STATIC library when a .cpp is emitted, else an INTERFACE library; it
# links stvkc::runtime and puts <bindir>/<target> on the include path: `#include "<name>.hpp"`.
#
# FORM, SCALAR and SIZE default to the scene's codegen.form, codegen.scalar and basis.size. NAME
# renames the generated namespace and files (stvk::models::<name>), so that two variants of one
# scene can live in one program. The form is resolved at configure time (the renderer's `--plan`),
# so the set of output files is known before anything runs. C4_LAYOUT picks the table form's C4
# layout (default auto: the renderer's choice by r and scalar); the others are for benchmarks that
# compare them.
#
# FORM, SCALAR and C4_LAYOUT take the renderer's choices (the schema's codegen.form,
# codegen.scalar and codegen.c4_layout, schema/settings.toml): the configure-time plan checks them,
# so a typo fails here, with the allowed values, and no list is kept in this file.
#
# STVKC_KERNEL_OPTIONS, when set, are compile options for the emitted .cpp alone, where the table
# kernels are: the stvkc build sets -mavx512f there on a machine that has it (its own code is built
# without AVX-512, see CMakeLists.txt). Nothing else needs them; the kernels take the vector width
# the .cpp is compiled for (runtime/stvk/pack.hpp).
#
# Works in the stvkc source tree (the in-tree stvkc, templates/ and generator/render/) and after
# `cmake --install`, through find_package(stvkc) (the installed stvkc, templates and renderer).
include_guard(GLOBAL)

# A build folder configured before the renderer became a package (generator/render/stvkc_render/)
# caches the old script path; drop it so the folder below is used.
if(STVKC_RENDER_SCRIPT MATCHES "/stvkc_render\\.py$")
  unset(STVKC_RENDER_SCRIPT CACHE)
  unset(STVKC_RENDER_SCRIPT)
endif()
if(NOT DEFINED STVKC_RENDER_SCRIPT)
  # In the source tree: this file is <src>/cmake/StvkcModel.cmake. The renderer is the folder
  # generator/render, run as a script (its __main__.py imports the stvkc_render package beside it).
  get_filename_component(_stvkc_root "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
  set(STVKC_RENDER_SCRIPT "${_stvkc_root}/generator/render")
  set(STVKC_TEMPLATES_DIR "${_stvkc_root}/templates")
endif()
# The settings schema the renderer reads: beside its package in an install, else the tree's.
if(EXISTS "${STVKC_RENDER_SCRIPT}/stvkc_render/settings.toml")
  set(STVKC_SCHEMA_FILE "${STVKC_RENDER_SCRIPT}/stvkc_render/settings.toml")
else()
  get_filename_component(STVKC_SCHEMA_FILE "${STVKC_RENDER_SCRIPT}/../../schema/settings.toml"
                         ABSOLUTE)
endif()
if(NOT DEFINED STVKC_PYTHON)
  if(NOT Python3_EXECUTABLE)
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
  endif()
  # The interpreter that runs the renderer; it must have Jinja2 (checked by the first --plan).
  set(STVKC_PYTHON "${Python3_EXECUTABLE}")
endif()

# The command line of the renderer, for `stvkc generate` and for scripts:
#   ${STVKC_PYTHON} ${STVKC_RENDER_SCRIPT} MODEL.json -o DIR [--form F] [--scalar S]
set(STVKC_PYTHON "${STVKC_PYTHON}" CACHE INTERNAL "Python 3 with Jinja2 that runs the renderer")
set(STVKC_RENDER_SCRIPT "${STVKC_RENDER_SCRIPT}" CACHE INTERNAL "the stvkc renderer (a folder)")
set(STVKC_TEMPLATES_DIR "${STVKC_TEMPLATES_DIR}" CACHE INTERNAL "the stvkc templates folder")

function(stvk_add_model target)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "SCENE;MODEL;FORM;SCALAR;SIZE;NAME;C4_LAYOUT" "")
  set(_where "stvk_add_model(${target})")
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "${_where}: unknown arguments ${ARG_UNPARSED_ARGUMENTS}; expected SCENE "
                        "or MODEL, FORM, SCALAR, SIZE, NAME, C4_LAYOUT")
  endif()
  if((ARG_SCENE AND ARG_MODEL) OR (NOT ARG_SCENE AND NOT ARG_MODEL))
    message(FATAL_ERROR "${_where}: give exactly one of SCENE <scene.toml> or MODEL <model.json>")
  endif()
  if(ARG_SIZE AND NOT ARG_SIZE MATCHES "^[1-9][0-9]*$")
    message(FATAL_ERROR "${_where}: SIZE is '${ARG_SIZE}', expected a whole number >= 1")
  endif()

  if(TARGET stvkc AND NOT TARGET stvkc::stvkc)
    set(_exe stvkc)  # the in-tree precompiler
  elseif(TARGET stvkc::stvkc)
    set(_exe stvkc::stvkc)  # the installed one
  else()
    message(FATAL_ERROR "${_where}: no stvkc executable target; call find_package(stvkc) first")
  endif()

  if(ARG_SCENE)
    get_filename_component(_input "${ARG_SCENE}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  else()
    get_filename_component(_input "${ARG_MODEL}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
  if(NOT EXISTS "${_input}")
    message(FATAL_ERROR "${_where}: ${_input} does not exist")
  endif()

  # The plan: name, resolved form, input files and outputs, from the renderer itself. It checks
  # FORM, SCALAR and C4_LAYOUT against the renderer's choices.
  set(_plan_args --plan "${_input}" --program "${_where}")
  foreach(_option FORM SCALAR C4_LAYOUT)
    if(ARG_${_option})
      string(TOLOWER "${_option}" _flag)
      string(REPLACE "_" "-" _flag "${_flag}")
      list(APPEND _plan_args --${_flag} "${ARG_${_option}}")
    endif()
  endforeach()
  if(ARG_SIZE)
    list(APPEND _plan_args --size "${ARG_SIZE}")
  endif()
  if(ARG_NAME)
    list(APPEND _plan_args --name "${ARG_NAME}")
  endif()
  execute_process(COMMAND "${STVKC_PYTHON}" "${STVKC_RENDER_SCRIPT}" ${_plan_args}
                  OUTPUT_VARIABLE _plan ERROR_VARIABLE _plan_err RESULT_VARIABLE _plan_rc)
  if(NOT _plan_rc EQUAL 0)
    message(FATAL_ERROR "${_plan_err}")  # it starts with ${_where}
  endif()
  foreach(_key name form depends outputs)
    string(REGEX MATCH "(^|\n)${_key}=([^\n]*)" _m "${_plan}")
    set(_${_key} "${CMAKE_MATCH_2}")
  endforeach()
  # Re-plan when the scene changes (its name, form or mesh may have changed), the rule that
  # resolves the form, or the schema (its defaults and choices).
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
                                        "${_input}" "${STVKC_RENDER_SCRIPT}/stvkc_render/forms.py"
                                        "${STVKC_SCHEMA_FILE}")

  set(_dir "${CMAKE_CURRENT_BINARY_DIR}/${target}")
  set(_json "${_dir}/${_name}.json")
  set(_bin "${_dir}/${_name}.bin")
  set(_size_args)
  if(ARG_SIZE)
    set(_size_args --size ${ARG_SIZE})
  endif()
  # The scene path the model (and so the generated preamble) records: relative to the project,
  # never absolute, so the generated code does not depend on where the tree is checked out.
  file(RELATIVE_PATH _input_rel "${CMAKE_SOURCE_DIR}" "${_input}")
  # Every file the precompute read (a .bou, a .veg include, a TetGen .ele, a basis file, ...)
  # comes back in its depfile, so an edit to any of them re-runs it: the C++ readers are the one
  # list of what a scene depends on (docs/model_format.md, "Inputs").
  set(_depfile_args)
  set(_depfile_flag)
  if(CMAKE_GENERATOR MATCHES "Ninja|Makefiles")
    set(_depfile_args DEPFILE "${_dir}/${_name}.d")
    set(_depfile_flag --depfile "${_dir}/${_name}.d")
  endif()
  if(ARG_SCENE OR ARG_SIZE)
    add_custom_command(
      OUTPUT "${_json}" "${_bin}"
      COMMAND "${CMAKE_COMMAND}" -E make_directory "${_dir}"
      COMMAND $<TARGET_FILE:${_exe}> precompute "${_input_rel}" -o "${_json}" ${_size_args}
              ${_depfile_flag} --quiet
      DEPENDS "${_input}" ${_depends} ${_exe} ${_depfile_args}
      WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}"
      COMMENT "stvkc precompute ${_input_rel} -> ${target}/${_name}.json"
      VERBATIM)
    set(_model "${_json}")
    set(_model_deps "${_json}" "${_bin}")
  else()
    set(_model "${_input}")
    set(_model_deps "${_input}" ${_depends})
  endif()

  set(_files ${_outputs})  # the plan's ';'-separated list is a CMake list
  set(_outputs)
  foreach(_f IN LISTS _files)
    list(APPEND _outputs "${_dir}/${_f}")
  endforeach()
  # The renderer resolves the form again (so the preamble says why: "form auto: table for r > 4")
  # and fails if that is not the planned one, rather than leave a planned output unwritten.
  # The renderer runs `stvkc layout` for the tables and the surface: the C++ side lays them out.
  set(_render_args "${_model}" -o "${_dir}" --expect-form "${_form}"
                   --templates "${STVKC_TEMPLATES_DIR}" --stvkc $<TARGET_FILE:${_exe}> --quiet)
  if(ARG_FORM)
    list(APPEND _render_args --form "${ARG_FORM}")
  endif()
  if(ARG_SCALAR)
    list(APPEND _render_args --scalar "${ARG_SCALAR}")
  endif()
  if(ARG_NAME)
    list(APPEND _render_args --name "${ARG_NAME}")
  endif()
  if(ARG_C4_LAYOUT)
    list(APPEND _render_args --c4-layout "${ARG_C4_LAYOUT}")
  endif()
  file(GLOB _templates CONFIGURE_DEPENDS "${STVKC_TEMPLATES_DIR}/*.j2")
  # The name lists are generator/common/cxx_keywords.inc (and cxx_taken_names.inc) and the
  # settings schema/settings.toml in the source tree, copies inside the package in an install
  # (the C++ side includes or compiles them, the renderer parses them).
  file(GLOB _render_sources CONFIGURE_DEPENDS "${STVKC_RENDER_SCRIPT}/*.py"
       "${STVKC_RENDER_SCRIPT}/stvkc_render/*.py" "${STVKC_RENDER_SCRIPT}/stvkc_render/*.inc"
       "${STVKC_RENDER_SCRIPT}/../common/cxx_keywords.inc"
       "${STVKC_RENDER_SCRIPT}/../common/cxx_taken_names.inc" "${STVKC_SCHEMA_FILE}")
  add_custom_command(
    OUTPUT ${_outputs}
    COMMAND "${STVKC_PYTHON}" "${STVKC_RENDER_SCRIPT}" ${_render_args}
    DEPENDS ${_model_deps} ${_templates} ${_render_sources} ${_exe}
    COMMENT "stvkc render ${target}: ${_files} (${_form})"
    VERBATIM)

  set(_cpp ${_outputs})
  list(FILTER _cpp INCLUDE REGEX "\\.cpp$")
  if(_cpp)
    add_library(${target} STATIC ${_outputs})
    if(STVKC_KERNEL_OPTIONS)
      target_compile_options(${target} PRIVATE ${STVKC_KERNEL_OPTIONS})
    endif()
    target_include_directories(${target} PUBLIC "${_dir}")
    # The .cpp compiles against the kernels alone (no Eigen: an #include of it fails there); what
    # links the model gets the whole runtime, steppers and Eigen included.
    target_link_libraries(${target} PRIVATE stvkc::kernels INTERFACE stvkc::runtime)
    target_compile_features(${target} PUBLIC cxx_std_20)
  else()
    # Header only: the sources make the INTERFACE library a build target that generates them.
    add_library(${target} INTERFACE ${_outputs})
    target_include_directories(${target} INTERFACE "${_dir}")
    target_link_libraries(${target} INTERFACE stvkc::runtime)
    target_compile_features(${target} INTERFACE cxx_std_20)
  endif()
  set_target_properties(${target} PROPERTIES STVKC_MODEL_NAME "${_name}" STVKC_MODEL_FORM "${_form}"
                                             STVKC_MODEL_DIR "${_dir}")
endfunction()

# In the stvkc project itself: install rules and the package config, so that a separate project
# can find_package(stvkc) and call stvk_add_model. Deferred to the end of the top-level
# CMakeLists.txt, where the stvkc and stvk_runtime targets exist.
if(PROJECT_NAME STREQUAL "stvkc" AND CMAKE_CURRENT_LIST_DIR STREQUAL "${PROJECT_SOURCE_DIR}/cmake")
  function(_stvkc_install_rules)
    include(GNUInstallDirs)
    include(CMakePackageConfigHelpers)
    set(_cmake_dir "${CMAKE_INSTALL_LIBDIR}/cmake/stvkc")
    set(_share "${CMAKE_INSTALL_DATADIR}/stvkc")
    set_target_properties(stvk_runtime PROPERTIES EXPORT_NAME runtime)
    set_target_properties(stvk_kernels PROPERTIES EXPORT_NAME kernels)
    install(TARGETS stvk_kernels stvk_runtime stvkc EXPORT stvkcTargets
            RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
    install(DIRECTORY "${PROJECT_SOURCE_DIR}/runtime/stvk" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
            FILES_MATCHING PATTERN "*.hpp")
    # share/stvkc/render/ (__main__.py and the stvkc_render package) finds share/stvkc/templates
    # beside it (../templates).
    install(DIRECTORY "${PROJECT_SOURCE_DIR}/generator/render/"
            DESTINATION "${_share}/render" FILES_MATCHING PATTERN "*.py"
            PATTERN "__pycache__" EXCLUDE)
    # The data files the C++ side includes (or compiles) and the renderer parses: one list of
    # names, one schema of settings.
    install(FILES "${PROJECT_SOURCE_DIR}/generator/common/cxx_keywords.inc"
                  "${PROJECT_SOURCE_DIR}/generator/common/cxx_taken_names.inc"
                  "${PROJECT_SOURCE_DIR}/schema/settings.toml"
            DESTINATION "${_share}/render/stvkc_render")
    install(DIRECTORY "${PROJECT_SOURCE_DIR}/templates/" DESTINATION "${_share}/templates"
            FILES_MATCHING PATTERN "*.j2")
    install(EXPORT stvkcTargets NAMESPACE stvkc:: DESTINATION "${_cmake_dir}")
    configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/stvkcConfig.cmake.in"
                                  "${PROJECT_BINARY_DIR}/stvkcConfig.cmake"
                                  INSTALL_DESTINATION "${_cmake_dir}" PATH_VARS _share)
    write_basic_package_version_file("${PROJECT_BINARY_DIR}/stvkcConfigVersion.cmake"
                                     COMPATIBILITY SameMinorVersion)
    install(FILES "${PROJECT_BINARY_DIR}/stvkcConfig.cmake"
                  "${PROJECT_BINARY_DIR}/stvkcConfigVersion.cmake"
                  "${PROJECT_SOURCE_DIR}/cmake/StvkcModel.cmake"
            DESTINATION "${_cmake_dir}")
  endfunction()
  cmake_language(DEFER CALL _stvkc_install_rules)
endif()
