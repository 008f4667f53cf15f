#include "frames_file.hpp"

#include <algorithm>
#include <vector>

#include "holotrack/io/csv_log.hpp"
#include "scene_json.hpp"

namespace holotrack::cli {

void write_frames_json(const io::Scenario& scenario, const sim::Log& log, const std::string& path) {
  const int rows = log.rows();
  const int stride = std::max(1, (rows + kMaxFrameSamples - 1) / kMaxFrameSamples);
  std::vector<int> samples;
  for (int k = 0; k < rows; k += stride) samples.push_back(k);
  if (rows > 0 && samples.back() != rows - 1) samples.push_back(rows - 1);
  SceneSampler sampler(scenario.problem);
  // The tip as logged (p_e - d = FK(true theta), log.csv), not recomputed: the page shows what the log says.
  for (const int k : samples)
    sampler.add(log.t_s[k], k, log.theta_rad.col(k), log.pe_m.col(k) - log.d_m.col(k));
  io::write_file_atomically(path, sampler.document(log.label, stride).dump() + "\n");
}

}  // namespace holotrack::cli
