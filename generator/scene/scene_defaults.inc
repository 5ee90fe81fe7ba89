// The scene defaults a build system needs before the precompute has run: stvk_add_model's plan
// (the renderer's `--plan`, generator/render/stvkc_render/cli.py) resolves the form and the output
// files from them. ONE place for both sides: scene.hpp expands these lines into constants its
// structs start from, the renderer parses them (an install copies this file into the package).
// Keep the form STVKC_SCENE_DEFAULT(type, name, value) with a literal value, one a line.

// [basis] size: the reduced dimension r (also what `auto` resolves the form from)
STVKC_SCENE_DEFAULT(int, basis_size, 20)
// [codegen]
STVKC_SCENE_DEFAULT(std::string_view, codegen_scalar, "double")
STVKC_SCENE_DEFAULT(std::string_view, codegen_form, "auto")
STVKC_SCENE_DEFAULT(bool, codegen_embed_mesh, false)
