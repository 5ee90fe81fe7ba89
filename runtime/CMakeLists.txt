# Header-only runtime that ships inside apps; never generator code.
#   stvkc::kernels  the model contract and the kernels a generated model's .cpp compiles against:
#                   no Eigen, so that .cpp may take other vector options than the rest of an app
#   stvkc::runtime  the kernels plus the steppers and solves, which use Eigen
add_library(stvk_kernels INTERFACE)
add_library(stvkc::kernels ALIAS stvk_kernels)
target_include_directories(stvk_kernels INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_compile_features(stvk_kernels INTERFACE cxx_std_20)

add_library(stvk_runtime INTERFACE)
add_library(stvkc::runtime ALIAS stvk_runtime)
target_link_libraries(stvk_runtime INTERFACE stvk_kernels Eigen3::Eigen)
