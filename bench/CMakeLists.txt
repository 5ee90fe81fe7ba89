file(GLOB STVKC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${STVKC_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE stvkc_core benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE STVKC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# The C4 layouts compared: the vectors of the generated kernels, whose layout choice it sets.
if(TARGET bench_c4_layouts)
  target_compile_options(bench_c4_layouts PRIVATE ${STVKC_KERNEL_OPTIONS})
endif()
# bench_solve times the written-out solve of templates/solve.j2 at every r it compares (and past
# WRITTEN_OUT_SOLVE_MAX_R, where it stops paying), rendered without a model and compiled like a
# model's .cpp, with the kernel options.
# The sizes it compares by default keep its build to about a minute of .ci/run; the sweep of
# docs/performance.md is -DSTVKC_BENCH_SOLVE_SIZES="4;6;8;10;12;13;14;15;16;18;20;24;26;28" with
# -DSTVKC_BENCH_SOLVE_SWEEP=ON (the same r for the loop versions; about 5 CPU minutes to build).
set(STVKC_BENCH_SOLVE_SIZES 4 10 13 16 20 24 28 CACHE STRING "r of bench_solve's written-out solves")
option(STVKC_BENCH_SOLVE_SWEEP "bench_solve times the loop solves at every r of the sweep" OFF)
if(STVKC_BENCH_SOLVE_SWEEP)
  target_compile_definitions(bench_solve PRIVATE STVKC_BENCH_SOLVE_SWEEP)
endif()
include(${PROJECT_SOURCE_DIR}/cmake/StvkcWrittenSolves.cmake)
stvkc_written_solves(stvkc_bench_written_solves COMMENT bench_solve SIZES ${STVKC_BENCH_SOLVE_SIZES})
target_link_libraries(bench_solve PRIVATE stvkc_bench_written_solves)

# The refinement-series tables against beam theory: a plain program, not a Google Benchmark one.
add_executable(convergence_table ${CMAKE_CURRENT_SOURCE_DIR}/convergence_table.cpp)
target_link_libraries(convergence_table PRIVATE stvkc_core)
target_compile_definitions(convergence_table PRIVATE STVKC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(convergence_table_3d ${CMAKE_CURRENT_SOURCE_DIR}/convergence_table_3d.cpp)
target_link_libraries(convergence_table_3d PRIVATE stvkc_core)
target_compile_definitions(convergence_table_3d PRIVATE STVKC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# This machine's FMA peak and cache/DRAM read bandwidth (one core), written as JSON for
# bench_runtime's "fraction of limit", in the vectors of the table kernels: only with the native
# build (it needs at least AVX2 and FMA).
if(STVKC_NATIVE)
  add_executable(machine_limits ${CMAKE_CURRENT_SOURCE_DIR}/machine_limits.cpp)
  target_link_libraries(machine_limits PRIVATE nlohmann_json::nlohmann_json stvkc::runtime)
  # The vectors of the generated kernels, so that the limits are theirs.
  target_compile_options(machine_limits PRIVATE ${STVKC_KERNEL_OPTIONS})
  get_directory_property(_stvkc_bench_opts COMPILE_OPTIONS)
  list(APPEND _stvkc_bench_opts ${STVKC_KERNEL_OPTIONS})
  string(JOIN " " _stvkc_bench_flags ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE} ${_stvkc_bench_opts})
  target_compile_definitions(machine_limits PRIVATE
    STVKC_COMPILE_FLAGS="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}: ${_stvkc_bench_flags}"
    STVKC_MACHINE_JSON="${CMAKE_CURRENT_BINARY_DIR}/machine.json")
endif()
if(TARGET bench_runtime)
  target_link_libraries(bench_runtime PRIVATE nlohmann_json::nlohmann_json)  # reads machine.json
  target_compile_definitions(bench_runtime PRIVATE
    STVKC_MACHINE_JSON="${CMAKE_CURRENT_BINARY_DIR}/machine.json")
endif()

# Generated models of examples/bench/scene.toml for bench_runtime (r = 5 … 60, both forms and
# scalars): minutes of precompute and compiling, so off by default (scripts/bench.sh turns it on).
option(STVKC_BENCH_MODELS "Build bench_runtime with generated models of the bench scene" OFF)
if(STVKC_BENCH_MODELS)
  add_subdirectory(models)
endif()

# The stability matrix of the reduced cantilever against the full-space reference (a plain
# program, not a Google Benchmark one); writes docs/stability_cells.csv and
# docs/stability_data.json, from which bench/stability_report.py writes docs/stability.md.
add_executable(stability_matrix ${CMAKE_CURRENT_SOURCE_DIR}/stability_matrix.cpp)
target_link_libraries(stability_matrix PRIVATE stvkc_core)
target_compile_definitions(stability_matrix PRIVATE STVKC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
