// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/retarget_stats.h"

#include <sstream>

#include "io/csv_text.h"

namespace ikopt {

std::string RetargetStatsCsv(const RetargetResult& result) {
  std::ostringstream out;
  out << "frame,solve_us,solve_cpu_us,iterations,status";
  const size_t n = result.link_names.size();
  for (size_t i = 0; i < n; ++i) {
    out << ',' << CsvField(result.link_names[i] + ":position_error") << ','
        << CsvField(result.link_names[i] + ":rotation_error");
  }
  for (size_t i = 0; i < n; ++i) {
    if (!result.contacts[i].empty()) {
      out << ',' << CsvField(result.link_names[i] + ":contact_slide") << ','
          << CsvField(result.link_names[i] + ":lock_error");
    }
  }
  out << ",lowest_floor_point,max_speed_ratio,max_speed_dof,reason\n";
  for (const RetargetFrameStats& f : result.frames) {
    out << f.frame << ',' << CsvNumber(f.solve_us) << ',' << CsvNumber(f.solve_cpu_us) << ','
        << f.iterations << ',' << f.status;
    for (size_t i = 0; i < n; ++i) {
      out << ',' << CsvNumber(f.position_error[i]) << ',' << CsvNumber(f.rotation_error[i]);
    }
    for (size_t i = 0; i < n; ++i) {
      if (!result.contacts[i].empty()) {
        out << ',' << CsvNumber(f.contact_slide[i]) << ',' << CsvNumber(f.lock_error[i]);
      }
    }
    out << ',' << CsvNumber(f.lowest_floor_point) << ',' << CsvNumber(f.max_speed_ratio) << ','
        << CsvField(f.max_speed_dof) << ',' << CsvField(f.reason) << '\n';
  }
  return out.str();
}

}  // namespace ikopt
