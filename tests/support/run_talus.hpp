#pragma once
// Shared by the tests that drive the built `talus` executable (tests/cli, tests/reliability).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace talus::testing {

struct CliResult {
  int code = -1;  ///< exit code; -1 if the process did not exit normally
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// An empty folder `<tmp>/talus_<name>_<pid>`, created anew.
inline std::filesystem::path fresh_dir(const std::string& name) {
  std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("talus_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// Runs `exe args` with `dir` as working folder and captures exit code, stdout and stderr (in files in
/// `dir`). With `timeout_s` > 0 the process is killed (SIGKILL, exit 137) after that many seconds.
inline CliResult run_talus(const std::filesystem::path& dir, const std::string& exe, const std::string& args,
                           int timeout_s = 0) {
  const std::string prefix = timeout_s > 0 ? "timeout -s KILL " + std::to_string(timeout_s) + " " : std::string();
  const std::string cmd =
      "cd '" + dir.string() + "' && " + prefix + "'" + exe + "' " + args + " >stdout.txt 2>stderr.txt";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(dir / "stdout.txt");
  r.err = slurp(dir / "stderr.txt");
  return r;
}

}  // namespace talus::testing
