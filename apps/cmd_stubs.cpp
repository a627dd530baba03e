// Subcommands whose implementation has not landed yet: they say so and exit non-zero.

#include "commands.hpp"
#include "the_sean/util/error.hpp"

namespace the_sean::apps {

namespace {
[[maybe_unused]] CommandFn AddStub(CLI::App& app, const char* name, const char* help) {
  CLI::App* sub = app.add_subcommand(name, help);
  sub->allow_extras();
  return [name]() -> int { TSB_THROW(NotImplementedError, "subcommand '{}' is not implemented yet", name); };
}
}  // namespace


}  // namespace the_sean::apps
