// Subcommands whose implementation has not landed yet: they say so and exit non-zero.

#include "commands.hpp"
#include "the_sean/util/error.hpp"

namespace the_sean::apps {

namespace {
CommandFn AddStub(CLI::App& app, const char* name, const char* help) {
  CLI::App* sub = app.add_subcommand(name, help);
  sub->allow_extras();
  return [name]() -> int { TSB_THROW(NotImplementedError, "subcommand '{}' is not implemented yet", name); };
}
}  // namespace

CommandFn AddInfoCommand(CLI::App& app) { return AddStub(app, "info", "summary of a recording (format, events, rates, calibration, GT)"); }
CommandFn AddSimulateCommand(CLI::App& app) { return AddStub(app, "simulate", "simulate a digital twin of a paper sequence"); }
CommandFn AddMapCommand(CLI::App& app) { return AddStub(app, "map", "mapping only, with ground-truth poses, scored against twin depth"); }

}  // namespace the_sean::apps
