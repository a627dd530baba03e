#pragma once
/// \file
/// Subcommands of the_sean_bench. Each Add*Command registers its options on `app` and returns
/// the function to run when that subcommand was chosen; the function returns the exit code and
/// may throw the library's typed exceptions (mapped to exit codes in main).

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

#include "the_sean/util/fs.hpp"

namespace the_sean::apps {

using CommandFn = std::function<int()>;

/// The twin folder of a sequence path: the folder itself, or the folder holding the file.
inline std::string TwinDirOf(const std::string& seq) {
  if (DirExists(seq)) return seq;
  const std::size_t slash = seq.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : seq.substr(0, slash);
}

CommandFn AddEvalCommand(CLI::App& app);
CommandFn AddInfoCommand(CLI::App& app);
CommandFn AddSimulateCommand(CLI::App& app);
CommandFn AddRunCommand(CLI::App& app);
CommandFn AddMapCommand(CLI::App& app);

}  // namespace the_sean::apps
