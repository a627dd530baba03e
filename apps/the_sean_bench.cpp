// the_sean_bench: one binary, subcommands simulate | info | run | map | eval.
// Exit codes: 0 success, 1 data/IO error, 2 usage or configuration error, 3 internal error,
// 130 interrupted (SIGINT / SIGTERM; the command unwinds and publishes nothing).

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <new>
#include <vector>

#include "commands.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/interrupt.hpp"

namespace {

int Fail(int code, const char* what) {
  std::fprintf(stderr, "the_sean_bench: error: %s\n", what);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace the_sean;
  CLI::App app{
      "the_sean_bench: stereo event visual odometry (ESVO / ESVO2 w/o IMU) with fixed-rate or SEAN\n"
      "(spiking Q-network) mapping/tracking triggers, dataset readers, digital-twin simulator and\n"
      "evo-exact evaluation.",
      "the_sean_bench"};
  app.set_version_flag("--version", std::string("the_sean_bench ") + TSB_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  const std::vector<std::pair<std::string, apps::CommandFn>> commands = {
      {"simulate", apps::AddSimulateCommand(app)}, {"info", apps::AddInfoCommand(app)},
      {"run", apps::AddRunCommand(app)},           {"map", apps::AddMapCommand(app)},
      {"eval", apps::AddEvalCommand(app)}};

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return Fail(2, fmt::format("{} (see --help)", e.what()).c_str());
  }

  const apps::CommandFn* fn = nullptr;
  for (const auto& [name, f] : commands) {
    if (app.got_subcommand(name)) fn = &f;
  }
  if (fn == nullptr) return Fail(2, "no subcommand given (see --help)");
  InstallInterruptHandler();
  try {
    return (*fn)();
  } catch (const InterruptedError& e) {
    return Fail(130, e.what());
  } catch (const UsageError& e) {
    return Fail(2, e.what());
  } catch (const ConfigError& e) {
    return Fail(2, e.what());
  } catch (const NotImplementedError& e) {
    return Fail(1, e.what());
  } catch (const InternalError& e) {
    return Fail(3, e.what());
  } catch (const Error& e) {
    return Fail(1, e.what());
  } catch (const std::bad_alloc&) {
    return Fail(1, "out of memory");
  } catch (const std::exception& e) {
    return Fail(3, fmt::format("unexpected exception: {}", e.what()).c_str());
  }
}
