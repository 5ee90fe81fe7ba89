# libFuzzer targets, one per parser (configure with -DSTVKC_FUZZ=ON and clang; scripts/fuzz.sh
# does both). Every stage library of the precompiler is instrumented with AddressSanitizer and
# UndefinedBehaviorSanitizer and libFuzzer's coverage, so a finding anywhere below a parser shows.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "STVKC_FUZZ=ON needs clang for libFuzzer (found ${CMAKE_CXX_COMPILER_ID}); "
                      "configure with -DCMAKE_CXX_COMPILER=clang++-14, as scripts/fuzz.sh does")
endif()

set(STVKC_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                     -fno-sanitize-recover=undefined)
foreach(_stage_library IN LISTS STVKC_STAGE_LIBRARIES)
  target_compile_options(${_stage_library} PRIVATE ${STVKC_FUZZ_FLAGS})
endforeach()

function(stvkc_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${STVKC_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()

# The scene reader with toml++ compiled in (header-only), so that the TOML parser itself is
# instrumented too rather than called in the system's shared library.
stvkc_fuzz_target(fuzz_scene fuzz_scene.cpp ${PROJECT_SOURCE_DIR}/generator/scene/scene_toml.cpp
                  ${PROJECT_SOURCE_DIR}/generator/scene/toml_text_check.cpp)
target_include_directories(fuzz_scene PRIVATE ${PROJECT_SOURCE_DIR}/generator)
target_compile_definitions(fuzz_scene PRIVATE TOML_HEADER_ONLY=1)
# The common stage (instrumented like the others) for what the reader uses from it: the bounded
# file read, the work limits, the warnings.
target_link_libraries(fuzz_scene PRIVATE stvkc_common Eigen3::Eigen fmt::fmt)

foreach(_target IN ITEMS basis model model_header)
  stvkc_fuzz_target(fuzz_${_target} fuzz_${_target}.cpp)
  target_link_libraries(fuzz_${_target} PRIVATE stvkc_core)
endforeach()
# The mesh readers need only the mesh stage (and common below it): a fuzz build of them alone does
# not compile the whole precompiler.
foreach(_target IN ITEMS gmsh triangle tetgen veg bou)
  stvkc_fuzz_target(fuzz_${_target} fuzz_${_target}.cpp)
  target_link_libraries(fuzz_${_target} PRIVATE stvkc_mesh)
endforeach()
# Both model targets edit the header as JSON.
target_link_libraries(fuzz_model PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(fuzz_model_header PRIVATE nlohmann_json::nlohmann_json)
add_custom_target(stvkc_fuzz DEPENDS fuzz_scene fuzz_gmsh fuzz_triangle fuzz_tetgen fuzz_veg
                                     fuzz_bou fuzz_basis fuzz_model fuzz_model_header)
