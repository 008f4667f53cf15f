#include "cli_error.hpp"

#include <exception>
#include <iostream>

#include "holotrack/error.hpp"

namespace holotrack::cli {

std::string one_line(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\r') continue;
    if (c == '\n') {
      if (i + 1 < text.size()) out += "; ";
      continue;
    }
    out += c;
  }
  return out;
}

void warn(const std::string& text) { std::cerr << "holotrack: warning: " << one_line(text) << "\n"; }

namespace {

// CLI11 reports a mistyped command as a missing one; name it instead.
bool refuse_unknown_command(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  const std::string word = argv[1];
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    if (sub->get_name() == word) return false;
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  std::cerr << "holotrack: unknown command '" << word << "'; expected one of: " << names << "\n";
  return true;
}

}  // namespace

int run(CLI::App& app, int argc, char** argv) noexcept {
  try {
    if (refuse_unknown_command(app, argc, argv)) return kExitUserError;
    try {
      app.parse(argc, argv);
      return kExitOk;
    } catch (const CLI::RuntimeError& e) {
      return e.get_exit_code();  // a callback's chosen exit code; it has reported already
    } catch (const CLI::ParseError& e) {
      if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
      std::cerr << "holotrack: " << one_line(e.what()) << " (holotrack --help lists the commands and options)\n";
      return kExitUserError;
    } catch (const Error& e) {
      std::cerr << "holotrack: " << one_line(e.what()) << "\n";
      return kExitUserError;
    } catch (const std::exception& e) {
      std::cerr << "holotrack: internal error: " << one_line(e.what()) << "\n";
      return kExitInternalError;
    } catch (...) {
      std::cerr << "holotrack: internal error: unknown exception\n";
      return kExitInternalError;
    }
  } catch (...) {  // printing itself failed
    return kExitInternalError;
  }
}

}  // namespace holotrack::cli
