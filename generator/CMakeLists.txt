# The offline precompiler: a library (stvkc_core) that tests and benchmarks link, and the CLI.
file(GLOB_RECURSE STVKC_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fem/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/basis/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reduced/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp)
add_library(stvkc_core STATIC ${STVKC_CORE_SOURCES})
target_include_directories(stvkc_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stvkc_core PUBLIC Eigen3::Eigen fmt::fmt tomlplusplus::tomlplusplus
                                        Spectra::Spectra nlohmann_json::nlohmann_json
                                        stvk_runtime)
target_compile_definitions(stvkc_core PUBLIC STVKC_VERSION="${PROJECT_VERSION}")
# Companions found at run time (common/tool_paths.cpp): the renderer runs on the interpreter that
# has Jinja2 (scripts/build.sh picks it); `stvkc report` compiles generated code with this
# compiler against the runtime and Eigen.
get_target_property(_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
list(GET _eigen_include 0 _eigen_include)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/common/tool_paths.cpp PROPERTIES
  COMPILE_DEFINITIONS "STVKC_PYTHON=\"${Python3_EXECUTABLE}\";STVKC_RENDER_SCRIPT=\"${CMAKE_CURRENT_SOURCE_DIR}/render/stvkc_render.py\";STVKC_RUNTIME_INCLUDE=\"${PROJECT_SOURCE_DIR}/runtime\";STVKC_EIGEN_INCLUDE=\"${_eigen_include}\";STVKC_CXX=\"${CMAKE_CXX_COMPILER}\";STVKC_SOLVER_DRIVER=\"${CMAKE_CURRENT_SOURCE_DIR}/report_driver/solver_driver.cpp\"")

file(GLOB STVKC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(stvkc ${STVKC_CLI_SOURCES})
target_link_libraries(stvkc PRIVATE stvkc_core CLI11::CLI11)

set_target_properties(stvkc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
