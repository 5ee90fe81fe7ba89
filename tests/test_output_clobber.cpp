// Outputs never clobber what they must not (issue 29's probes, each of which was exit 0 with data
// lost): an -o naming the scene or its mesh, a FIFO, a device or a socket; two precomputes into
// one name at once; a SIGINT in the middle of a run; a reduced run that diverges; a VTK folder
// holding a longer, earlier series.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "common/error.hpp"
#include "model/model_file.hpp"
#include "test_temp_path.hpp"

namespace stvkc {
namespace {

namespace fs = std::filesystem;

const fs::path kBinary = fs::path(STVKC_BINARY_DIR) / "stvkc";

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

class OutputClobber : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test_temp_path(std::string("stvkc_OutputClobber_") +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy_file(STVKC_SOURCE_DIR "/examples/cantilever/refine/beam_20x2.msh", dir_ / "beam.msh");
    scene("s.toml", 10, "");
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  // A scene on the coarse beam with `steps` steps of dt and `integrator` added to [integrator].
  void scene(const std::string& name, int steps, const std::string& integrator,
             double dt = 0.001) const {
    std::ofstream(dir_ / name) << fmt::format(
        "name = \"clobber\"\n[mesh]\nfile = \"beam.msh\"\n[material]\nyoungs_modulus = 1.0e7\n"
        "poisson_ratio = 0.3\ndensity = 1000.0\nthickness = 0.01\n[[constraints]]\n"
        "group = \"clamp\"\n[[loads]]\nkind = \"gravity\"\nacceleration = [0.0, -9.81]\n"
        "[integrator]\ndt = {}\nsteps = {}\n{}[basis]\nlinear_modes = 4\nsize = 4\n",
        dt, steps, integrator);
  }
  // Exit status and stderr of `stvkc args`, run in dir_.
  std::pair<int, std::string> run(const std::string& args) const {
    const int status = std::system(fmt::format("cd '{}' && '{}' {} >/dev/null 2>err.txt",
                                               dir_.string(), kBinary.string(), args)
                                       .c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir_ / "err.txt")};
  }
  // No hidden temporary of an output is left in dir_.
  void expect_no_temporaries() const {
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos)
          << "a temporary was left: " << e.path();
  }
  fs::path dir_;
};

TEST_F(OutputClobber, InputsOfTheCommandAreRefused) {
  const std::string scene_bytes = slurp(dir_ / "s.toml"), mesh_bytes = slurp(dir_ / "beam.msh");
  for (const char* out : {"s.toml", "beam.msh", "./s.toml"}) {
    const auto [code, err] = run(fmt::format("simulate s.toml --full --quiet -o {}", out));
    EXPECT_EQ(code, 1) << out << "\n" << err;
    EXPECT_NE(err.find("is an input of this command"), std::string::npos) << err;
    EXPECT_NE(err.find("name another output"), std::string::npos) << err;
  }
  // A hard link is the same file under another name.
  fs::create_hard_link(dir_ / "beam.msh", dir_ / "alias.csv");
  const auto [code, err] = run("static s.toml --full --quiet -o alias.csv");
  EXPECT_EQ(code, 1) << err;
  EXPECT_NE(err.find("(read as "), std::string::npos) << err;
  EXPECT_EQ(slurp(dir_ / "s.toml"), scene_bytes);
  EXPECT_EQ(slurp(dir_ / "beam.msh"), mesh_bytes);
  // A model cut onto itself.
  ASSERT_EQ(run("precompute s.toml --quiet -o m").first, 0);
  const std::string model = slurp(dir_ / "m.json");
  EXPECT_EQ(run("precompute m.json --size 2 -o m").first, 1);
  EXPECT_EQ(slurp(dir_ / "m.json"), model);
  expect_no_temporaries();
}

TEST_F(OutputClobber, SpecialFilesAreRefusedAndLeftAlone) {
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0644), 0);
  fs::create_symlink("/dev/zero", dir_ / "zero");
  // A Unix socket bound in the folder (the path is short enough for sun_path).
  const int sock = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(sock, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::string sock_path = (dir_ / "sock").string();
  ASSERT_LT(sock_path.size(), sizeof addr.sun_path);
  std::strcpy(addr.sun_path, sock_path.c_str());
  ASSERT_EQ(::bind(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  for (const auto& [out, kind] : {std::pair{"fifo", "a FIFO (named pipe)"},
                                  std::pair{"zero", "a character device (a symlink to /dev/zero)"},
                                  std::pair{"sock", "a socket"}}) {
    const auto [code, err] = run(fmt::format("static s.toml --full --quiet -o {}", out));
    EXPECT_EQ(code, 1) << out << "\n" << err;
    EXPECT_NE(err.find(fmt::format("{}: is {}", out, kind)), std::string::npos) << err;
  }
  ::close(sock);
  struct stat st {};
  ASSERT_EQ(::stat((dir_ / "fifo").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  ASSERT_EQ(::stat((dir_ / "sock").c_str(), &st), 0);
  EXPECT_TRUE(S_ISSOCK(st.st_mode));
  EXPECT_TRUE(fs::is_symlink(dir_ / "zero"));
  // A symlink to a regular file is written through: the link stays, its file gets the output.
  std::ofstream(dir_ / "real.csv") << "earlier\n";
  fs::create_symlink("real.csv", dir_ / "link.csv");
  ASSERT_EQ(run("static s.toml --full --quiet -o link.csv").first, 0);
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  EXPECT_EQ(slurp(dir_ / "real.csv").rfind("time,", 0), 0u);
  expect_no_temporaries();
}

// Two precomputes of different sizes into one name at once, many times: each round ends with a
// header and payload of one run (read_model checks their sizes and digests against each other).
// Without the lock, 13 of 150 rounds ended mixed in the probe.
TEST_F(OutputClobber, ConcurrentPrecomputesLandAsPairs) {
  scene("a.toml", 10, "");
  for (int round = 0; round < 40; ++round) {
    const int status = std::system(
        fmt::format("cd '{0}' && ('{1}' precompute s.toml --size 3 --quiet -o m & '{1}' "
                    "precompute a.toml --size 4 --quiet -o m & wait) >/dev/null 2>&1",
                    dir_.string(), kBinary.string())
            .c_str());
    ASSERT_EQ(status, 0);
    try {
      const int r = read_model(dir_ / "m.json").r;
      EXPECT_TRUE(r == 3 || r == 4) << r;
    } catch (const Error& e) {
      FAIL() << "round " << round << ": " << e.what();
    }
  }
  expect_no_temporaries();
}

// SIGINT and SIGTERM in the middle of a run: no hidden temporary is left, the earlier output is
// whole, and the exit status says which signal ended it.
TEST_F(OutputClobber, SignalsLeaveNoTemporaries) {
  scene("long.toml", 200000, "");
  for (const int sig : {SIGINT, SIGTERM}) {
    std::ofstream(dir_ / "t.csv") << "earlier\n";
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::chdir(dir_.c_str());
      ::execl(kBinary.c_str(), "stvkc", "simulate", "long.toml", "--full", "--quiet", "-o", "t.csv",
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    // Until the run has its temporary (the CSV's is created before the first step).
    bool started = false;
    for (int i = 0; i < 300 && !started; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      for (const auto& e : fs::directory_iterator(dir_))
        started = started || e.path().filename().string().starts_with(".t.csv.tmp.");
    }
    ASSERT_TRUE(started) << "the run made no temporary";
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ::kill(pid, sig);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
    EXPECT_EQ(slurp(dir_ / "t.csv"), "earlier\n");
    expect_no_temporaries();
  }
}

// A reduced run that diverges (central differences far past their stable dt) writes nothing:
// the earlier trajectory stays whole, and the message says so.
TEST_F(OutputClobber, DivergedReducedRunKeepsTheEarlierTrajectory) {
  scene("explicit.toml", 200, "beta = 0.0\n", 0.5);
  std::ofstream(dir_ / "t.csv") << "earlier\n";
  const auto [code, err] = run("simulate explicit.toml --reduced --quiet -o t.csv");
  EXPECT_EQ(code, 1) << err;
  EXPECT_NE(err.find("diverged at step"), std::string::npos) << err;
  EXPECT_NE(err.find("t.csv was not written"), std::string::npos) << err;
  EXPECT_EQ(slurp(dir_ / "t.csv"), "earlier\n");
  expect_no_temporaries();
}

// The full-space reference judges its own run with the reduced steppers' energy rule: central
// differences at 5 times the coarse beam's explicit limit (1.93e-4 s) grew to 3e60 m, and
// gamma = 0.1 to 1.4e32 m, both with exit 0 and the CSV replaced.
TEST_F(OutputClobber, DivergedFullRunKeepsTheEarlierTrajectory) {
  scene("explicit.toml", 200, "beta = 0.0\n", 0.001);
  scene("gamma.toml", 200, "gamma = 0.1\n", 0.001);
  std::ofstream(dir_ / "t.csv") << "earlier\n";
  for (const char* command : {"simulate explicit.toml --full --quiet -o t.csv",
                              "simulate gamma.toml --full --quiet -o t.csv"}) {
    const auto [code, err] = run(command);
    EXPECT_EQ(code, 1) << command << ": " << err;
    EXPECT_NE(err.find("the full-space simulation diverged at step"), std::string::npos) << err;
    EXPECT_NE(err.find("t.csv was not written"), std::string::npos) << err;
    EXPECT_EQ(slurp(dir_ / "t.csv"), "earlier\n");
    expect_no_temporaries();
  }
  const auto [code, err] = run("simulate explicit.toml --full --quiet -o t.csv");
  EXPECT_NE(err.find("warning: explicit.toml: dt = 0.001 s is 5 times the explicit limit"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("of the mesh (120 free DOFs)"), std::string::npos) << err;
  EXPECT_NE(err.find("stable only below the explicit limit"), std::string::npos) << err;
  const auto [gcode, gerr] = run("simulate gamma.toml --full --quiet -o t.csv");
  EXPECT_NE(gerr.find("integrator.gamma = 0.1 is below 1/2"), std::string::npos) << gerr;
}

// A series into a folder that holds a longer one of the same name: the stale frames go, files
// of other names stay.
TEST_F(OutputClobber, VtkFolderKeepsOnlyTheNewSeries) {
  scene("short.toml", 4, "");
  ASSERT_EQ(run("simulate s.toml --full --quiet -o t.csv --vtk vtk").first, 0);
  EXPECT_TRUE(fs::exists(dir_ / "vtk" / "clobber_000010.vtu"));
  std::ofstream(dir_ / "vtk" / "notes.txt") << "mine\n";
  ASSERT_EQ(run("simulate short.toml --full --quiet -o t.csv --vtk vtk").first, 0);
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "vtk"))
    frames += e.path().extension() == ".vtu";
  EXPECT_EQ(frames, 5);  // steps 0 to 4
  EXPECT_FALSE(fs::exists(dir_ / "vtk" / "clobber_000005.vtu"));
  EXPECT_TRUE(fs::exists(dir_ / "vtk" / "notes.txt"));
}

}  // namespace
}  // namespace stvkc
