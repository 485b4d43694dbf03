// The subcommands of the `holistic` tool. Each cmd_<name>.cc registers itself with
// HOLISTIC_COMMAND: a function that adds its options to a CLI11 subcommand and returns
// the function that runs it. Exit codes: 0 success, 2 bad input or usage (the message
// names the file, the JSON path and the reason), 1 internal failure.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace holistic::cli {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

using Runner = std::function<int()>;
using Registrar = Runner (*)(CLI::App& subcommand);

struct Command {
  std::string name;
  std::string about;
  Registrar registrar;
  int order;  // position in --help
};

// All commands linked into the binary, in --help order.
std::vector<Command>& commands();

struct CommandRegistration {
  CommandRegistration(const char* name, const char* about, Registrar registrar, int order) {
    commands().push_back({name, about, registrar, order});
  }
};

}  // namespace holistic::cli

// Registers a subcommand from its own source file (order: position in --help).
#define HOLISTIC_COMMAND(name, about, registrar, order) \
  static const ::holistic::cli::CommandRegistration holistic_command_##registrar{name, about, registrar, order}
