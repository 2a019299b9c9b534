// `revolvec llm ping [CONFIG] [--set llm.KEY=VALUE ...]`: one tiny request to
// the endpoint a run configuration names (evolution/llm/llm_ping.h), so a
// wrong key, model, URL or request shape shows before a long run. Exit 0
// when the endpoint answers, 1 when it does not, 2 for a configuration or
// usage error.
#include <fmt/format.h>

#include <iostream>

#include "cli/evolve_commands.h"
#include "evolution/llm/chat_client.h"
#include "evolution/llm/llm_ping.h"
#include "evolution/run/config.h"

namespace rv::cli {

int run_llm_ping(const LlmPingArgs& args) {
  using namespace rv::evo;
  try {
    RunConfig c = args.config ? load_config(*args.config, args.set) : parse_config("", "(defaults)", args.set);
    if (c.llm.model.empty()) {
      std::cerr << "revolvec llm ping: llm.model is not set (in the configuration, or --set llm.model=NAME)\n";
      return 2;
    }
    PingReport r = ping_endpoint(c.llm, api_key_from_env(c.llm));
    std::cout << r.text;
    return r.ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "revolvec llm ping: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace rv::cli
