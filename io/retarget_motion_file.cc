// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/retarget_motion_file.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/csv_text.h"
#include "skeleton/kinematics.h"

namespace ikopt {
namespace {

const char* const kRootColumns[] = {"frame",   "time",    "root_x",  "root_y", "root_z",
                                    "root_qx", "root_qy", "root_qz", "root_qw"};
constexpr int kNumRootColumns = 9;

// The floating base's DOF (those of the joint carrying the root link of the URDF).
std::vector<bool> BaseDofs(const Skeleton& sk, int* first, FrameId* root_link) {
  std::vector<bool> base(sk.num_dofs(), false);
  for (int j = 0; j < sk.num_joints(); ++j) {
    const JointInfo& ji = sk.joint(JointId{j});
    if (ji.type == JointType::kFloating && ji.parent_frame == sk.root_frame()) {
      for (int k = 0; k < ji.num_dofs; ++k) base[ji.first_dof + k] = true;
      *first = ji.first_dof;
      *root_link = ji.child_frame;
      return base;
    }
  }
  throw std::invalid_argument("the robot has no floating base above its root link");
}

}  // namespace

Eigen::VectorXd RobotMotion::Configuration(const Skeleton& robot, int t) const {
  if (t < 0 || t >= num_frames()) throw std::invalid_argument("frame row out of range");
  int first = 0;
  FrameId root;
  BaseDofs(robot, &first, &root);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.num_dofs());
  const Eigen::Vector3d zyx = root_q[t].normalized().toRotationMatrix().eulerAngles(2, 1, 0);
  for (int k = 0; k < 3; ++k) {
    q[first + k] = root_p[t][k];
    q[first + 3 + k] = zyx[k];
  }
  for (size_t c = 0; c < dof_names.size(); ++c) {
    q[robot.GetDof(dof_names[c], "column")] = joints(t, static_cast<int>(c));
  }
  return q;
}

std::string RobotMotionCsv(const RetargetResult& result) {
  const Skeleton& sk = *result.robot;
  int first = 0;
  FrameId root;
  const std::vector<bool> base = BaseDofs(sk, &first, &root);
  std::ostringstream out;
  for (int c = 0; c < kNumRootColumns; ++c) out << (c ? "," : "") << kRootColumns[c];
  for (int d = 0; d < sk.num_dofs(); ++d) {
    if (!base[d]) out << ',' << CsvField(sk.dof_name(d));
  }
  out << '\n';
  Kinematics kin(sk);
  Eigen::Quaterniond prev(1, 0, 0, 0);
  for (size_t i = 0; i < result.q.size(); ++i) {
    const Eigen::VectorXd& q = result.q[i];
    kin.Update(q);
    const Eigen::Vector3d p = kin.FramePosition(root);
    Eigen::Quaterniond r(kin.FrameRotation(root));
    r.normalize();
    if ((i == 0 && r.w() < 0.0) || (i > 0 && r.coeffs().dot(prev.coeffs()) < 0.0)) {
      r.coeffs() = -r.coeffs();
    }
    prev = r;
    const int frame = result.first_frame + static_cast<int>(i);
    out << frame << ',' << CsvNumber(frame * result.frame_time, 17);
    for (int k = 0; k < 3; ++k) out << ',' << CsvNumber(p[k], 17);
    out << ',' << CsvNumber(r.x(), 17) << ',' << CsvNumber(r.y(), 17) << ',' << CsvNumber(r.z(), 17)
        << ',' << CsvNumber(r.w(), 17);
    for (int d = 0; d < sk.num_dofs(); ++d) {
      if (!base[d]) out << ',' << CsvNumber(q[d], 17);
    }
    out << '\n';
  }
  return out.str();
}

Expected<RobotMotion> ParseRobotMotionCsv(const std::string& text, const std::string& source) {
  using E = Expected<RobotMotion>;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  RobotMotion m;
  auto where = [&](int l) { return source + ":" + std::to_string(l) + ": "; };
  if (!std::getline(in, line)) return E::Error(source + ": empty file (no header)");
  ++line_no;
  const std::vector<std::string> header = SplitCsvLine(line);
  bool header_ok = static_cast<int>(header.size()) >= kNumRootColumns;
  for (int c = 0; header_ok && c < kNumRootColumns; ++c) header_ok = header[c] == kRootColumns[c];
  if (!header_ok) {
    return E::Error(where(1) +
                    "header: expected frame,time,root_x,root_y,root_z,root_qx,"
                    "root_qy,root_qz,root_qw,<joints>");
  }
  m.dof_names.assign(header.begin() + kNumRootColumns, header.end());
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> f = SplitCsvLine(line);
    if (f.size() != header.size()) {
      return E::Error(where(line_no) + "expected " + std::to_string(header.size()) +
                      " fields, got " + std::to_string(f.size()));
    }
    std::vector<double> v(f.size());
    for (size_t c = 0; c < f.size(); ++c) {
      errno = 0;
      char* end = nullptr;
      v[c] = std::strtod(f[c].c_str(), &end);
      if (f[c].empty() || end != f[c].c_str() + f[c].size() || errno == ERANGE ||
          !std::isfinite(v[c])) {
        return E::Error(where(line_no) + header[c] + ": not a finite number: '" + f[c] + "'");
      }
    }
    const Eigen::Vector4d qv(v[5], v[6], v[7], v[8]);
    if (std::abs(qv.norm() - 1.0) > 1e-6) {
      return E::Error(where(line_no) + "root_q: not a unit quaternion");
    }
    if (v[0] != std::floor(v[0]) || std::abs(v[0]) > 1e9) {
      return E::Error(where(line_no) + "frame: not an integer");
    }
    m.frame.push_back(static_cast<int>(v[0]));
    m.time.push_back(v[1]);
    m.root_p.emplace_back(v[2], v[3], v[4]);
    m.root_q.emplace_back(v[8], v[5], v[6], v[7]);
    rows.push_back(std::move(v));
  }
  m.joints.resize(static_cast<int>(rows.size()), static_cast<int>(m.dof_names.size()));
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < m.dof_names.size(); ++c) {
      m.joints(static_cast<int>(r), static_cast<int>(c)) = rows[r][kNumRootColumns + c];
    }
  }
  return m;
}

Expected<RobotMotion> ReadRobotMotionFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Expected<RobotMotion>::Error(path + ": cannot open file");
  std::ostringstream s;
  s << f.rdbuf();
  return ParseRobotMotionCsv(s.str(), path);
}

}  // namespace ikopt
