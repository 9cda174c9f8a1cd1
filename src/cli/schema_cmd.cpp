// tractionlab schema [--markdown | --json | --metrics]: the scenario keys as Markdown
// tables (the ones in docs/scenarios.md), as a JSON Schema for editors, or the
// metrics table of docs/metrics.md.
#include <cstring>
#include <iostream>

#include "tractionlab/scenario/schema.hpp"
#include "tractionlab/sim/metrics.hpp"

namespace tl::cli {

int schema_main(int argc, char** argv) {
  bool json = false, metrics = false;
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0) json = true;
    else if (std::strcmp(argv[i], "--markdown") == 0) json = false;
    else if (std::strcmp(argv[i], "--metrics") == 0) metrics = true;
    else {
      std::cerr << "tractionlab schema: unknown option '" << argv[i] << "' (expected --markdown, --json or --metrics)\n";
      return 2;
    }
  }
  std::cout << (metrics ? metrics_markdown() : json ? schema_json() : schema_markdown());
  std::cout.flush();
  return std::cout ? 0 : 4;
}

}  // namespace tl::cli
