// `jali` entry point: dispatches to the registered subcommands and turns every error that
// escapes one into a single line on stderr with exit code 2 (exceptions stay at the edge).
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string_view>

#include "runtime/rt/huge_page_heap.h"
#include "tools/command.h"

namespace jali::cli {
std::vector<Command>& command_registry() {
  static std::vector<Command> registry;
  return registry;
}
}  // namespace jali::cli

namespace {

void print_usage(std::FILE* out) {
  auto commands = jali::cli::command_registry();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  std::fprintf(out, "jali-rt: real-time JALI lip sync\n\nusage: jali <command> [options]\n\ncommands:\n");
  for (const auto& c : commands)
    std::fprintf(out, "  %-10.*s %.*s\n", static_cast<int>(c.name.size()), c.name.data(),
                 static_cast<int>(c.summary.size()), c.summary.data());
  std::fprintf(out, "\n'jali <command> --help' shows a command's options.\n");
}

}  // namespace

int main(int argc, char** argv) {
  // Streams' state in 2 MB pages: fewer TLB misses per block (runtime/rt/huge_page_heap.h).
  jali::rt::reexec_with_huge_page_heap(argv);
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  const std::string_view name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_usage(stdout);
    return 0;
  }
  for (const auto& c : jali::cli::command_registry()) {
    if (c.name != name) continue;
    try {
      return c.run(argc - 1, argv + 1);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "jali %s: error: %s\n", argv[1], e.what());
      return 2;
    }
  }
  std::fprintf(stderr, "jali: error: unknown command '%s' (see 'jali --help')\n", argv[1]);
  return 2;
}
