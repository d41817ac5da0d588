#pragma once
// The report of a study: one self-contained HTML page (docs/runs.md).

#include <string>
#include <vector>

namespace sectornav::tools {

struct ReportOptions {
  std::string dir;                     // a batch output directory...
  std::vector<std::string> more_dirs;  // ...or, with these, shard folders of one study
  std::string out = "report.html";
  double success_error_m = 3 * 0.0254;
};
int run_report(const ReportOptions& o);

}  // namespace sectornav::tools
