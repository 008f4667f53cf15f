// libFuzzer target: any bytes as a scenario file. io::load_scenario either returns a validated scenario or
// throws holotrack::Error; any other exception, a crash or a sanitizer report is a finding.
// The input is written to <tmp>/holotrack_fuzz_<pid>/examples/thesis/scenario.yaml next to a link
// <tmp>/holotrack_fuzz_<pid>/models -> the source tree's models/, so that "../../models/..." (the seed corpus,
// copies of examples/thesis) resolves.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "holotrack/error.hpp"
#include "holotrack/io/scenario.hpp"

namespace {

std::string scenario_path() {
  namespace fs = std::filesystem;
  static const std::string path = [] {
    const fs::path root = fs::temp_directory_path() / ("holotrack_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(root / "examples" / "thesis");
    std::error_code ec;
    fs::create_directory_symlink(fs::path(HOLOTRACK_SOURCE_DIR) / "models", root / "models", ec);
    return (root / "examples" / "thesis" / "scenario.yaml").string();
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = scenario_path();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)holotrack::io::load_scenario(path);
  } catch (const holotrack::Error&) {
  }
  return 0;
}
