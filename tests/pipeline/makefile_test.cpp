// The Makefile workflow (issue 6): the chain runs end to end, and a stage reruns only when
// its own inputs change: editing [inject] replans inject and post, not generate, compact
// or shear; an untouched config plans nothing.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {
struct Made {
  int exit_code;
  std::string output;
};

Made make(const std::string& args, const fs::path& dir) {
  const fs::path log = dir / "make.log";
  const std::string build = fs::path(GOUGE_BIN_DIR).parent_path().string();
  const std::string cmd = "make --no-print-directory -C " + std::string(GOUGE_SOURCE_DIR) +
                          "/pipeline BUILD=" + build + " RUN=" + (dir / "run").string() +
                          " CONFIG=" + (dir / "scene.toml").string() + " THREADS=1 " + args +
                          " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
}

bool plans(const Made& m, const std::string& program) {
  return m.output.find("/gouge-" + program + " ") != std::string::npos;
}
} // namespace

TEST(Makefile, RerunsOnlyTheStagesWhoseInputsChanged) {
  // The process id in the name: two suites (two checkouts) may run side by side.
  const fs::path dir =
      fs::temp_directory_path() / ("gouge-test-makefile-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(std::string(GOUGE_SOURCE_DIR) + "/tests/pipeline/tiny_pipeline.toml",
                dir / "scene.toml");
  const Made all = make("", dir);
  ASSERT_EQ(all.exit_code, 0) << all.output;
  for (const char* f : {"generate.h5", "compact.h5", "shear.h5", "inject.h5", "inject.csv",
                        "inject-start.h5", "post/particles.pvd", "post/injection-series.png",
                        "post/injection-start.png", "post/shear-series.png"})
    EXPECT_TRUE(fs::exists(dir / "run" / f)) << f;

  // Nothing changed: nothing to run.
  const Made again = make("-n", dir);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  for (const char* p : {"generate", "compact", "shear", "inject", "post"})
    EXPECT_FALSE(plans(again, p)) << p << " replanned with nothing changed:\n" << again.output;

  // A later stage's section changes: only that stage and what follows it.
  {
    std::ifstream in(dir / "scene.toml");
    std::stringstream s;
    s << in.rdbuf();
    std::string text = s.str();
    const auto at = text.find("pressure_step = 2e5");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 19, "pressure_step = 3e5");
    std::ofstream(dir / "scene.toml") << text;
  }
  const Made plan = make("-n", dir);
  ASSERT_EQ(plan.exit_code, 0) << plan.output;
  EXPECT_TRUE(plans(plan, "inject")) << plan.output;
  EXPECT_TRUE(plans(plan, "post")) << plan.output;
  for (const char* p : {"generate", "compact", "shear"})
    EXPECT_FALSE(plans(plan, p)) << p << " replanned for an [inject] edit:\n" << plan.output;

  // And the same for a bad edit: a one-line error naming the key, nothing run.
  std::ofstream(dir / "scene.toml", std::ios::app) << "\n[post]\ncolour = 1\n";
  const Made bad = make("", dir);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("[post] colour: unknown key"), std::string::npos) << bad.output;
}
