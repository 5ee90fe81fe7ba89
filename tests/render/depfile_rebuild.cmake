# A stvk_add_model build re-runs the precompute when any file the model was built from changes,
# not only the scene: here a .bou clamp and a .veg *INCLUDE (both used to leave the model stale).
# Installs the built stvkc into a scratch prefix, writes a project that embeds a Vega scene, and
# builds it three times: as is, after the .bou moved a vertex, after the include was edited.
#   cmake -DBUILD_DIR=<stvkc build> -DSOURCE_DIR=<stvkc source> -DWORK=<scratch> -DPYTHON=<python3>
#         -P depfile_rebuild.cmake
include("${CMAKE_CURRENT_LIST_DIR}/../cmake/standalone_example.cmake")
stvkc_install_scratch(depfile_rebuild.cmake)
set(src "${WORK}/src")
file(COPY "${SOURCE_DIR}/examples/two_material_bar/bar.veg" DESTINATION "${src}")
file(RENAME "${src}/bar.veg" "${src}/part.veg")
file(READ "${SOURCE_DIR}/examples/two_material_bar/bar.bou" clamp)
file(WRITE "${src}/clamp.bou" "${clamp}")
file(WRITE "${src}/main.veg" "*INCLUDE part.veg\n")
file(WRITE "${src}/bar.toml" "name = \"bar\"\n[mesh]\nfile = \"main.veg\"\n[[constraints]]\n"
                             "file = \"clamp.bou\"\n[basis]\nlinear_modes = 3\nsize = 4\n"
                             "[codegen]\nform = \"unrolled\"\n")
file(WRITE "${src}/CMakeLists.txt" "cmake_minimum_required(VERSION 3.25)\n"
                                   "project(depfile_rebuild LANGUAGES CXX)\n"
                                   "find_package(stvkc 0.1 REQUIRED CONFIG)\n"
                                   "stvk_add_model(bar_model SCENE bar.toml)\n")
run("configure" "${CMAKE_COMMAND}" -S "${src}" -B "${WORK}/build" -G Ninja
    "-DCMAKE_PREFIX_PATH=${WORK}/prefix" "-DPython3_EXECUTABLE=${PYTHON}")

# Builds bar_model; `expect` is whether the precompute must have run.
function(build label expect)
  run("build (${label})" "${CMAKE_COMMAND}" --build "${WORK}/build" --target bar_model -j 1)
  string(FIND "${out}" "stvkc precompute" at)
  if(expect AND at EQUAL -1)
    message(FATAL_ERROR "${label}: the precompute did not re-run:\n${out}")
  elseif(NOT expect AND NOT at EQUAL -1)
    message(FATAL_ERROR "${label}: the precompute re-ran with no input changed:\n${out}")
  endif()
endfunction()
build("first build" TRUE)
build("nothing changed" FALSE)
# The depfile names every input, the ones the scene does not name directly too.
file(READ "${WORK}/build/bar_model/bar.d" deps)
foreach(f bar.toml main.veg part.veg clamp.bou)
  string(FIND "${deps}" "${src}/${f}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "bar.d does not list ${f}:\n${deps}")
  endif()
endforeach()
string(REPLACE " 169," "" moved "${clamp}")
file(WRITE "${src}/clamp.bou" "${moved}")
build("the clamp moved" TRUE)
file(APPEND "${src}/part.veg" "# edited\n")
build("the include edited" TRUE)
build("nothing changed again" FALSE)
message(STATUS "depfile_rebuild: the precompute re-ran after each input's edit, and only then")
