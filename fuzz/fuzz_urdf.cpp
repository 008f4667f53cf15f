// libFuzzer target: any bytes as a URDF document. model::parse_urdf either returns a chain or throws
// holotrack::Error; any other exception, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "holotrack/error.hpp"
#include "holotrack/model/urdf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    // The root's single leaf, as a scenario without base_link/tip_link asks; and the Baxter names.
    (void)holotrack::model::parse_urdf(xml, {}, "fuzz.urdf");
  } catch (const holotrack::Error&) {
  }
  try {
    (void)holotrack::model::parse_urdf(xml, {"base", "right_hand"}, "fuzz.urdf");
  } catch (const holotrack::Error&) {
  }
  return 0;
}
