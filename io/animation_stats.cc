// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/animation_stats.h"

#include <sstream>

#include "io/csv_text.h"

namespace ikopt {

std::string AnimationStatsCsv(const AnimationResult& result) {
  std::ostringstream out;
  out << "frame,solve_us,solve_cpu_us,iterations,status,solver_status";
  for (const std::string& g : result.goal_names) out << ',' << CsvField(g);
  out << ",max_joint_velocity,max_velocity_joint,root_speed,reason\n";
  for (const AnimationFrameStats& f : result.frames) {
    out << f.frame << ',' << CsvNumber(f.solve_us) << ',' << CsvNumber(f.solve_cpu_us) << ','
        << f.iterations << ',' << f.status << ',' << f.solver_status;
    for (size_t i = 0; i < result.goal_names.size(); ++i) {
      out << ',' << (i < f.goal_error.size() ? CsvNumber(f.goal_error[i]) : "");
    }
    out << ',' << CsvNumber(f.max_joint_velocity) << ',' << CsvField(f.max_velocity_joint) << ','
        << CsvNumber(f.root_speed) << ',' << CsvField(f.reason) << '\n';
  }
  return out.str();
}

}  // namespace ikopt
