// model_check MODEL.json: reads a model file with the C++ reader (generator/model/model_file.cpp)
// and reports the verdict, for tests/model_contract/check_contract.py, which feeds the same files
// to the renderer's reader and requires the same verdict. Exit 0: accepted; 1: refused (the
// message on stderr); 3: anything else escaped the reader, which is a bug in it.
// model_check --scene-defaults: prints, as JSON, the defaults of a scene that sets nothing, which
// the same script compares with the ones the renderer's plan assumes.
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <string_view>

#include "common/error.hpp"
#include "model/model_file.hpp"
#include "scene/scene.hpp"

int main(int argc, char** argv) {
  if (argc == 2 && std::string_view(argv[1]) == "--scene-defaults") {
    const stvkc::Scene s;
    fmt::print(
        "{{\"basis.size\": {}, \"codegen.scalar\": \"{}\", \"codegen.form\": \"{}\", "
        "\"codegen.embed_mesh\": {}}}\n",
        s.basis.size, s.codegen.scalar, s.codegen.form, s.codegen.embed_mesh);
    return 0;
  }
  if (argc != 2) {
    fmt::print(stderr, "usage: model_check MODEL.json\n");
    return 2;
  }
  try {
    const stvkc::ReducedModel m = stvkc::read_model(argv[1]);
    fmt::print("ok: {} (r = {})\n", m.name, m.r);
    return 0;
  } catch (const stvkc::Error& e) {
    fmt::print(stderr, "refused: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "internal error (not a stvkc::Error): {}\n", e.what());
    return 3;
  }
}
