// model_check MODEL.json: reads a model file with the C++ reader (generator/model/model_file.cpp)
// and reports the verdict, for tests/model_contract/check_contract.py, which feeds the same files
// to the renderer's reader and requires the same verdict. Exit 0: accepted; 1: refused (the
// message on stderr); 3: anything else escaped the reader, which is a bug in it.
// model_check --scene-defaults: prints, as JSON, the defaults of a scene that sets nothing, which
// the same script compares with schema/settings.toml's.
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <string>
#include <string_view>
#include <utility>

#include "common/error.hpp"
#include "model/model_file.hpp"
#include "scene/scene.hpp"

int main(int argc, char** argv) {
  if (argc == 2 && std::string_view(argv[1]) == "--scene-defaults") {
    // Written from the structs, not from the schema: the check is that they start from it.
    const stvkc::Scene s;
    const stvkc::Load load;
    const auto& in = s.integrator;
    const auto& b = s.basis;
    const auto str = [](std::string_view v) { return fmt::format("\"{}\"", v); };
    const std::pair<const char*, std::string> defaults[] = {
        {"material.plane", str(s.material.plane == stvkc::Plane::Stress ? "stress" : "strain")},
        {"material.thickness", fmt::format("{}", s.material.thickness)},
        {"loads[].start", fmt::format("{}", load.start)},
        {"damping.mass", fmt::format("{}", s.damping.mass)},
        {"damping.stiffness", fmt::format("{}", s.damping.stiffness)},
        {"integrator.dt", fmt::format("{}", in.dt)},
        {"integrator.steps", fmt::format("{}", in.steps)},
        {"integrator.beta", fmt::format("{}", in.beta)},
        {"integrator.gamma", fmt::format("{}", in.gamma)},
        {"integrator.newton_iterations", fmt::format("{}", in.newton_iterations)},
        {"integrator.on_failure", str(in.on_failure)},
        {"integrator.retry_iterations", fmt::format("{}", in.retry_iterations)},
        {"integrator.max_substeps", fmt::format("{}", in.max_substeps)},
        {"integrator.energy_tolerance", fmt::format("{}", in.energy_tolerance)},
        {"integrator.tolerance", fmt::format("{}", in.tolerance)},
        {"integrator.max_newton_iterations", fmt::format("{}", in.max_newton_iterations)},
        {"basis.linear_modes", fmt::format("{}", b.linear_modes)},
        {"basis.modal_derivatives", fmt::format("{}", b.modal_derivatives)},
        {"basis.size", fmt::format("{}", b.size)},
        {"basis.orthonormalize", fmt::format("{}", b.orthonormalize)},
        {"basis.load_vectors", fmt::format("{}", b.load_vectors)},
        {"codegen.scalar", str(s.codegen.scalar)},
        {"codegen.form", str(s.codegen.form)},
        {"codegen.embed_mesh", fmt::format("{}", s.codegen.embed_mesh)},
    };
    std::string json = "{";
    for (const auto& [key, value] : defaults)
      json += fmt::format("{}\"{}\": {}", json.size() > 1 ? ", " : "", key, value);
    fmt::print("{}}}\n", json);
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
