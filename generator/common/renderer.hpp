#pragma once
// The Jinja2 renderer (the generator/render folder, package stvkc_render) as a function call.
#include <filesystem>
#include <string>

#include "common/subprocess.hpp"

namespace stvkc {

struct RenderRequest {
  std::filesystem::path model;  // MODEL.json
  std::filesystem::path out_dir;
  std::string form;       // empty: the model's codegen.form
  std::string scalar;     // empty: the model's codegen.scalar
  std::string name;       // empty: the model's name
  std::string program;    // what its messages start with ("stvkc generate"); empty: stvkc_render
  std::string c4_layout;  // empty: the renderer's choice by r and scalar
};

ProcessResult run_renderer(const RenderRequest& request);

}  // namespace stvkc
