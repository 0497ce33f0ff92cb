#pragma once
// `coxswain field`: the field battery (docs/field.md), or one of its cases with --case N.
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace coxswain::cli {

struct FieldArgs {
  std::string battery, out_dir, controllers = "aftc,annc,los-pid";
  std::vector<std::string> sets;
  int threads = 0;
  long long stride = 1, case_index = -1;
  bool quiet = false, force = false;
};

/// Declares the subcommand and its options (filled into `args` by the parse).
CLI::App* add_field_command(CLI::App& app, FieldArgs& args);

/// Runs it; returns the exit code.
int run_field_command(int argc, char** argv, const FieldArgs& args);

}  // namespace coxswain::cli
