#pragma once
// A fresh scratch folder per test for inline mesh files, shared by the mesh reader suites.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.hpp"
#include "mesh/mesh_io.hpp"
#include "test_temp_path.hpp"

namespace stvkc {

class MeshFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = test_temp_path(std::string("stvkc_") + info->test_suite_name() + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }

  // The message of the error reading `name` throws, or a failure if it does not throw.
  std::string error_of(const std::string& name) const {
    try {
      read_mesh(dir_ / name, name);
    } catch (const Error& e) {
      return e.what();
    }
    ADD_FAILURE() << "reading " << name << " did not throw";
    return {};
  }

  // Reading `name` fails, and the message contains `needle`.
  void expect_error(const std::string& name, const std::string& needle) const {
    const std::string message = error_of(name);
    EXPECT_NE(message.find(needle), std::string::npos) << message;
  }

  std::filesystem::path dir_;
};

// `text` with the first `from` replaced by `to` (a failure when there is none).
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

}  // namespace stvkc
