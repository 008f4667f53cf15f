#pragma once
// The report of an output directory (docs/outputs.md, "report.html"): DIR/report.html, and on request figures in
// DIR/figures/, written by scripts/report/holotrack_report.py run as a child process.
#include <string>

namespace holotrack::cli {

struct ReportResult {
  bool written = false;
  std::string problem;  // why not, as one line, when !written
};

// Where the report script is: $HOLOTRACK_REPORT_SCRIPT when set, else the installed copy next to the executable
// (<prefix>/share/holotrack/report/), else the source tree's (a path fixed at build time).
std::string report_script_path();

// Runs the script on dir with the interpreter $HOLOTRACK_PYTHON (default /usr/bin/python3 when it exists, which
// is where Debian's packages are importable, else python3 from PATH); figures: the matplotlib figures too
// (--figures). The script's "wrote ..." line goes to stdout; its error line becomes ReportResult::problem.
ReportResult write_report(const std::string& dir, double band_mm = 5.0, bool figures = false);

// `holotrack view`: DIR/view.html, the 3D view of DIR/view_frames.json alone (the script's --view).
ReportResult write_view_page(const std::string& dir);

// For the end of `run` and `sweep`: writes the report, and when it cannot, warns on stderr and carries on (the
// run's own files are written already; `holotrack report DIR` can draw it later).
void report_after_command(const std::string& dir);

}  // namespace holotrack::cli
