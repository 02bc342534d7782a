// Running a built program from a test: exit code, stdout and stderr (shared by the program tests).
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace dem::test {

struct ProgramResult {
  int code = -1;  // exit status, or -1 if the program did not exit normally (a crash)
  std::string out, err;
};

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string shell_quote(const std::string& s) { return "'" + s + "'"; }

// Runs `exe ARGS` (each argument quoted for the shell), capturing its exit code, stdout and stderr.
inline ProgramResult run_program(const std::string& exe, const std::vector<std::string>& args) {
  namespace fs = std::filesystem;
  static int counter = 0;
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const fs::path out = fs::temp_directory_path() / ("program_test_out_" + tag);
  const fs::path err = fs::temp_directory_path() / ("program_test_err_" + tag);
  std::string cmd = shell_quote(exe);
  for (const auto& a : args) cmd += ' ' + shell_quote(a);
  cmd += " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string());
  const int status = std::system(cmd.c_str());
  ProgramResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

}  // namespace dem::test
