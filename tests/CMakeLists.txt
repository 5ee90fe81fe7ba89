include(GoogleTest)
file(GLOB STVKC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(stvkc_tests ${STVKC_TEST_SOURCES})
# nlohmann_json: test_bad_input edits model files (the model stage uses it only privately).
target_link_libraries(stvkc_tests PRIVATE stvkc_core nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(stvkc_tests PRIVATE
  STVKC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STVKC_BINARY_DIR="${PROJECT_BINARY_DIR}")
# The 3D refinement series is shared with bench/convergence_table_3d (bench/cantilever_3d_series.hpp).
target_include_directories(stvkc_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)
if(STVKC_PCH)
  target_precompile_headers(stvkc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/precompiled.hpp)
endif()
gtest_discover_tests(stvkc_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)

# No generator file includes a later stage (the order is generator/CMakeLists.txt's).
add_test(NAME layering
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/layering/check_layering.py
                 --root ${PROJECT_SOURCE_DIR} --stages ${STVKC_STAGES})

# --- Generated code (renderer, golden files, generated models) -----------------------------------
# The renderer's unit tests, the golden files (generated/) and a compile-and-compare check of
# synthetic models with every C++ compiler found (-Werror).
add_test(NAME render_unit
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/render/test_render.py)
add_test(NAME golden COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/golden/check_golden.py)
# One model-file contract: the C++ reader (model_check) and the renderer's reader give the same
# verdict on every corrupted model tests/model_contract writes, and on the valid ones.
add_executable(stvkc_model_check model_check.cpp)
target_link_libraries(stvkc_model_check PRIVATE stvkc_core)
add_test(NAME model_contract
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/model_contract/check_contract.py
                 --cxx-reader $<TARGET_FILE:stvkc_model_check>)
# generate and report in 2 GB of address space (ulimit -v), as in a small container.
add_test(NAME low_memory
         COMMAND ${PROJECT_SOURCE_DIR}/tests/low_memory/run_low_memory.sh $<TARGET_FILE:stvkc>
                 ${PROJECT_SOURCE_DIR})
# A whole small report with the Ritz and POD bases: the CSV's bound columns, finite, below the errors.
add_test(NAME report_bases
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/report_bases/check_report_bases.py
                 --stvkc $<TARGET_FILE:stvkc> --source ${PROJECT_SOURCE_DIR})
set_tests_properties(report_bases PROPERTIES TIMEOUT 300)
find_program(STVKC_GXX NAMES g++)
find_program(STVKC_CLANGXX NAMES clang++)
set(_stvkc_compilers)
foreach(_cxx IN ITEMS STVKC_GXX STVKC_CLANGXX)
  if(${_cxx})
    list(APPEND _stvkc_compilers --cxx ${${_cxx}})
  endif()
endforeach()
get_target_property(_stvkc_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
list(GET _stvkc_eigen_inc 0 _stvkc_eigen_inc)
add_test(NAME render_compile
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/render/check_generated.py
                 ${_stvkc_compilers} --runtime ${PROJECT_SOURCE_DIR}/runtime --eigen ${_stvkc_eigen_inc})
set_tests_properties(render_compile PROPERTIES TIMEOUT 1200)
# The renderer runs `stvkc layout` for the table form's tables and a 3D mesh's surface.
set_tests_properties(render_unit golden render_compile PROPERTIES
                     ENVIRONMENT "STVKC=$<TARGET_FILE:stvkc>")

# The goldens compile warning-free as part of the test build (and stvkc_tests steps them).
file(GLOB STVKC_GOLDEN_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generated/*/*.cpp)
add_library(stvkc_golden_models STATIC ${STVKC_GOLDEN_SOURCES})
target_include_directories(stvkc_golden_models PUBLIC ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(stvkc_golden_models PRIVATE stvkc::kernels INTERFACE stvkc::runtime)
target_compile_options(stvkc_golden_models PRIVATE -Werror)
# Variants rendered at build time by stvk_add_model: float, and a cut to r = 6 in both forms from
# the committed model file; the lbracket scene through the whole precompute.
set(_stvkc_cantilever ${PROJECT_SOURCE_DIR}/generated/cantilever/model/cantilever.json)
stvk_add_model(stvkc_gen_cantilever_float MODEL ${_stvkc_cantilever} SCALAR float
               NAME cantilever_float)
stvk_add_model(stvkc_gen_cantilever6_unrolled MODEL ${_stvkc_cantilever} SIZE 6 FORM unrolled
               NAME cantilever6_unrolled)
stvk_add_model(stvkc_gen_cantilever6_unrolled_float MODEL ${_stvkc_cantilever} SIZE 6
               FORM unrolled SCALAR float NAME cantilever6_unrolled_float)
stvk_add_model(stvkc_gen_cantilever6_table MODEL ${_stvkc_cantilever} SIZE 6 FORM table
               NAME cantilever6_table)
stvk_add_model(stvkc_gen_cantilever6_table_float MODEL ${_stvkc_cantilever} SIZE 6 FORM table
               SCALAR float NAME cantilever6_table_float)
# The distinct entries of C4 (C4_LAYOUT symmetric; auto picks it from r = 38 only), in both scalars
# and with plain loops.
stvk_add_model(stvkc_gen_cantilever_symmetric MODEL ${_stvkc_cantilever} FORM table
               C4_LAYOUT symmetric NAME cantilever_symmetric)
stvk_add_model(stvkc_gen_cantilever_symmetric_float MODEL ${_stvkc_cantilever} FORM table
               SCALAR float C4_LAYOUT symmetric NAME cantilever_symmetric_float)
stvk_add_model(stvkc_gen_cantilever_symmetric_portable MODEL ${_stvkc_cantilever} FORM table
               C4_LAYOUT symmetric NAME cantilever_symmetric_portable)
target_compile_definitions(stvkc_gen_cantilever_symmetric_portable PRIVATE STVK_PORTABLE_KERNELS)
# The table kernels written with plain loops instead of vector extensions (stvk/pack.hpp).
stvk_add_model(stvkc_gen_cantilever_portable MODEL ${_stvkc_cantilever} FORM table
               NAME cantilever_portable)
stvk_add_model(stvkc_gen_cantilever_float_portable MODEL ${_stvkc_cantilever} FORM table
               SCALAR float NAME cantilever_float_portable)
stvk_add_model(stvkc_gen_cantilever6_portable MODEL ${_stvkc_cantilever} SIZE 6 FORM table
               NAME cantilever6_portable)
target_compile_definitions(stvkc_gen_cantilever_portable PRIVATE STVK_PORTABLE_KERNELS)
target_compile_definitions(stvkc_gen_cantilever6_portable PRIVATE STVK_PORTABLE_KERNELS)
target_compile_definitions(stvkc_gen_cantilever_float_portable PRIVATE STVK_PORTABLE_KERNELS)
stvk_add_model(stvkc_gen_lbracket6 SCENE ${PROJECT_SOURCE_DIR}/examples/lbracket/scene.toml SIZE 6
               NAME lbracket6)
# Tetrahedra: the 3D cantilever through the whole precompute, with its embedded surface.
stvk_add_model(stvkc_gen_cantilever3d6 SCENE ${PROJECT_SOURCE_DIR}/examples/cantilever_3d/scene.toml
               SIZE 6 NAME cantilever3d6)
# A render mesh ([render]): the 3D cantilever with a finer OBJ surface (tests/test_render_mesh.cpp).
stvk_add_model(stvkc_gen_cantilever3d_render6
               SCENE ${PROJECT_SOURCE_DIR}/examples/cantilever_3d/render.toml SIZE 6
               NAME cantilever3d_render6)
set(_stvkc_gen_models stvkc_golden_models stvkc_gen_cantilever3d6 stvkc_gen_cantilever3d_render6
    stvkc_gen_cantilever_float
    stvkc_gen_cantilever6_unrolled stvkc_gen_cantilever6_unrolled_float
    stvkc_gen_cantilever6_table stvkc_gen_cantilever6_table_float stvkc_gen_lbracket6
    stvkc_gen_cantilever_portable stvkc_gen_cantilever_float_portable stvkc_gen_cantilever6_portable
    stvkc_gen_cantilever_symmetric stvkc_gen_cantilever_symmetric_float
    stvkc_gen_cantilever_symmetric_portable)
foreach(_t IN LISTS _stvkc_gen_models)
  get_target_property(_type ${_t} TYPE)
  if(NOT _type STREQUAL "INTERFACE_LIBRARY")
    target_compile_options(${_t} PRIVATE -Werror)
  endif()
endforeach()
target_link_libraries(stvkc_tests PRIVATE ${_stvkc_gen_models})
# The written-out solve of templates/solve.j2 at sizes no example scene has, both scalars, compiled
# like a model's .cpp (the kernel options, no Eigen): tests/test_written_solve.cpp.
include(${PROJECT_SOURCE_DIR}/cmake/StvkcWrittenSolves.cmake)
stvkc_written_solves(stvkc_test_written_solves COMMENT stvkc_tests SIZES 1 2 3 4 5 7 10 13 16 20 24)
target_compile_options(stvkc_test_written_solves PRIVATE -Werror)
target_link_libraries(stvkc_tests PRIVATE stvkc_test_written_solves)
# find_package(stvkc) + stvk_add_model from an install, with examples/embed.
add_test(NAME embed_example
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${PROJECT_BINARY_DIR}/embed_example
                 -DPYTHON=${Python3_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/tests/render/embed_example.cmake)
set_tests_properties(embed_example PROPERTIES TIMEOUT 1200)
# An edited .bou or .veg include re-runs a stvk_add_model precompute (its depfile).
add_test(NAME depfile_rebuild
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK=${PROJECT_BINARY_DIR}/depfile_rebuild -DPYTHON=${Python3_EXECUTABLE}
                 -P ${PROJECT_SOURCE_DIR}/tests/render/depfile_rebuild.cmake)
set_tests_properties(depfile_rebuild PROPERTIES TIMEOUT 600)
# examples/interactive the same way, then a scripted session under Xvfb checked on its screenshots.
add_test(NAME interactive_app
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${PROJECT_BINARY_DIR}/interactive_app
                 -DPYTHON=${Python3_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/tests/interactive/interactive_app.cmake)
set_tests_properties(interactive_app PROPERTIES TIMEOUT 1200 SKIP_REGULAR_EXPRESSION "interactive_app: SKIPPED")
