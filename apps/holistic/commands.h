// The subcommands of the `holistic` tool. Each registers its options on the CLI11 app
// and returns the function that runs it; exit codes: 0 success, 2 bad input or usage
// (the message names the file, the JSON path and the reason), 1 internal failure.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace holistic::cli {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

using Runner = std::function<int()>;

Runner register_infer(CLI::App& app);
Runner register_validate(CLI::App& app);

}  // namespace holistic::cli
