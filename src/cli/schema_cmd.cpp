// tractionlab schema [--markdown | --json]: the scenario keys as Markdown tables
// (the ones in docs/scenarios.md) or as a JSON Schema for editors.
#include <cstring>
#include <iostream>

#include "tractionlab/scenario/schema.hpp"

namespace tl::cli {

int schema_main(int argc, char** argv) {
  bool json = false;
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0) json = true;
    else if (std::strcmp(argv[i], "--markdown") == 0) json = false;
    else {
      std::cerr << "tractionlab schema: unknown option '" << argv[i] << "' (expected --markdown or --json)\n";
      return 2;
    }
  }
  std::cout << (json ? schema_json() : schema_markdown());
  std::cout.flush();
  return std::cout ? 0 : 4;
}

}  // namespace tl::cli
