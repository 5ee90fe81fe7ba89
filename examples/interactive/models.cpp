// The models compiled into the app (CMakeLists.txt's stvk_add_model lines).
#include "app_model.hpp"
#include "cantilever_lma_r10.hpp"
#include "cantilever_r10.hpp"
#include "cantilever_r30.hpp"
#include "cantilever_r5.hpp"

std::vector<std::unique_ptr<AppModel>> make_models() {
  namespace m = stvk::models;
  std::vector<std::unique_ptr<AppModel>> out;
  out.push_back(std::make_unique<CompiledModel<m::cantilever_r5::Model>>("cantilever_r5"));
  out.push_back(std::make_unique<CompiledModel<m::cantilever_r10::Model>>("cantilever_r10"));
  out.push_back(std::make_unique<CompiledModel<m::cantilever_r30::Model>>("cantilever_r30"));
  out.push_back(
      std::make_unique<CompiledModel<m::cantilever_lma_r10::Model>>("cantilever_lma_r10"));
  return out;
}
