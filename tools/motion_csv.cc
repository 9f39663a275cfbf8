// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "tools/motion_csv.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace ikopt::cli {
namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    cells.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

Expected<RobotMotion> ReadRobotMotionCsv(const std::string& path, const Skeleton& skeleton,
                                         const Eigen::VectorXd& base) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Expected<RobotMotion>::Error(path + ": cannot open file");
  std::string line;
  if (!std::getline(in, line)) return Expected<RobotMotion>::Error(path + ":1: empty file");
  const std::vector<std::string> header = SplitCsv(line);
  const std::vector<std::string> root = {"frame",   "time",    "root_x",  "root_y", "root_z",
                                         "root_qx", "root_qy", "root_qz", "root_qw"};
  std::map<std::string, int> column;
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (!column.emplace(header[c], static_cast<int>(c)).second) {
      return Expected<RobotMotion>::Error(path + ":1: column '" + header[c] + "' appears twice");
    }
  }
  for (const std::string& r : root) {
    if (!column.count(r)) {
      return Expected<RobotMotion>::Error(path + ":1: missing column '" + r +
                                          "' (header: frame,time,root_x,...,root_qw,<joints>)");
    }
  }
  std::vector<std::pair<int, int>> dof_columns;  // (column, dof)
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (std::find(root.begin(), root.end(), header[c]) != root.end()) continue;
    int dof = -1;
    for (int i = 0; i < skeleton.num_dofs(); ++i) {
      if (skeleton.dof_name(i) == header[c]) dof = i;
    }
    if (dof < 0) {
      return Expected<RobotMotion>::Error(path + ":1: column '" + header[c] +
                                          "' is not a DOF of model " + skeleton.name());
    }
    dof_columns.emplace_back(static_cast<int>(c), dof);
  }
  RobotMotion m;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = SplitCsv(line);
    const std::string where = path + ":" + std::to_string(number) + ": ";
    if (cells.size() != header.size()) {
      return Expected<RobotMotion>::Error(where + "expected " + std::to_string(header.size()) +
                                          " values, found " + std::to_string(cells.size()));
    }
    std::vector<double> v(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      v[c] = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || *end != '\0' || !std::isfinite(v[c])) {
        return Expected<RobotMotion>::Error(where + "column '" + header[c] + "': '" + cells[c] +
                                            "' is not a finite number");
      }
    }
    Eigen::Quaterniond q(v[column["root_qw"]], v[column["root_qx"]], v[column["root_qy"]],
                         v[column["root_qz"]]);
    if (q.norm() < 1e-9) {
      return Expected<RobotMotion>::Error(where + "root quaternion is zero");
    }
    q.normalize();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = q.toRotationMatrix();
    X.translation() =
        Eigen::Vector3d(v[column["root_x"]], v[column["root_y"]], v[column["root_z"]]);
    Eigen::VectorXd config = base;
    for (const auto& [c, dof] : dof_columns) config[dof] = v[c];
    m.times.push_back(v[column["time"]]);
    m.X_WR.push_back(X);
    m.qs.push_back(config);
  }
  if (m.qs.empty()) return Expected<RobotMotion>::Error(path + ": no frames after the header");
  return m;
}

}  // namespace ikopt::cli
