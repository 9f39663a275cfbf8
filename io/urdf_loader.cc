// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/urdf_loader.h"

#include <console_bridge/console.h>
#include <pthread.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "io/default_model.h"
#include "io/urdfdom_common.h"

namespace ikopt {
namespace {

// urdfdom walks the link tree recursively (parsing, and again when the model is destroyed), so
// a deep chain overflows a default 8 MiB stack: 200 000 serial joints crashed it with SIGSEGV.
// The parse, the conversion and the model's destruction therefore run on a thread whose stack
// grows with the number of joints. std::thread cannot size its stack, so this is POSIX threads
// directly (what std::thread wraps here).
constexpr long long kMaxJoints = 1000000;       // beyond: refused, see below
constexpr size_t kStackBase = size_t{8} << 20;  // 8 MiB
constexpr size_t kStackPerJoint = 1024;         // bytes per joint, measured need < 100

bool RunWithStack(size_t stack_bytes, const std::function<void()>& work) {
  pthread_attr_t attr;
  if (pthread_attr_init(&attr) != 0) return false;
  bool ok = pthread_attr_setstacksize(&attr, stack_bytes) == 0;
  pthread_t thread;
  auto trampoline = [](void* arg) -> void* {
    (*static_cast<const std::function<void()>*>(arg))();
    return nullptr;
  };
  ok = ok &&
       pthread_create(&thread, &attr, trampoline, const_cast<std::function<void()>*>(&work)) == 0;
  pthread_attr_destroy(&attr);
  if (ok) pthread_join(thread, nullptr);
  return ok;
}

// An upper bound of the number of joints: the "<joint" tags of the text.
long long CountJointTags(const std::string& xml) {
  long long n = 0;
  for (size_t i = xml.find("<joint"); i != std::string::npos; i = xml.find("<joint", i + 6)) ++n;
  return n;
}

Expected<Skeleton> Convert(const urdf::ModelInterface& model, const std::string& source,
                           const UrdfOptions& options) {
  SkeletonBuilder builder(model.getName());
  for (const auto& [name, link] : model.links_) {
    Inertial inertial;
    if (link->inertial) {
      inertial.mass = link->inertial->mass;
      const auto& p = link->inertial->origin.position;
      inertial.p_LC = Eigen::Vector3d(p.x, p.y, p.z);
      if (!std::isfinite(inertial.mass) || inertial.mass < 0.0 || !inertial.p_LC.allFinite()) {
        return Expected<Skeleton>::Error(source + ": link '" + name +
                                         "': <inertial> mass must be finite and >= 0");
      }
    }
    builder.AddLink(name, inertial);
  }
  for (const auto& [name, joint] : model.joints_) {
    JointSpec js;
    js.name = name;
    js.parent_link = joint->parent_link_name;
    js.child_link = joint->child_link_name;
    js.X_PJ = UrdfPoseToIsometry(joint->parent_to_joint_origin_transform);
    js.axis = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z);
    switch (joint->type) {
      case urdf::Joint::REVOLUTE:
        js.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        js.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        js.type = JointType::kPrismatic;
        break;
      case urdf::Joint::FIXED:
        js.type = JointType::kFixed;
        break;
      case urdf::Joint::FLOATING: {
        js.type = JointType::kFloating;
        js.channels = FloatingJointChannels();
        break;
      }
      case urdf::Joint::PLANAR:
        return Expected<Skeleton>::Error(source + ": joint '" + name +
                                         "': planar joints are not supported");
      default:
        return Expected<Skeleton>::Error(source + ": joint '" + name + "': unknown joint type");
    }
    if (js.type == JointType::kRevolute || js.type == JointType::kPrismatic) {
      if (!joint->limits) {
        return Expected<Skeleton>::Error(source + ": joint '" + name +
                                         "': <limit> is required for revolute/prismatic joints");
      }
      js.lower = joint->limits->lower;
      js.upper = joint->limits->upper;
    }
    // <limit velocity> (urdfdom reads a missing one as 0): a speed limit where it is positive.
    if (joint->limits && !(joint->limits->velocity >= 0.0)) {
      return Expected<Skeleton>::Error(source + ": joint '" + name +
                                       "': <limit velocity> must be >= 0");
    }
    if (js.type != JointType::kFixed && joint->limits && joint->limits->velocity > 0.0 &&
        std::isfinite(joint->limits->velocity)) {
      js.max_speed = joint->limits->velocity;
    }
    if (joint->mimic) {
      js.mimic_joint = joint->mimic->joint_name;
      js.mimic_multiplier = joint->mimic->multiplier;
      js.mimic_offset = joint->mimic->offset;
    }
    builder.AddJoint(js);
  }
  if (options.floating_base) builder.AddFloatingBase();
  try {
    return builder.Build();
  } catch (const std::invalid_argument& e) {
    return Expected<Skeleton>::Error(source + ": " + e.what());
  }
}

}  // namespace

Expected<Skeleton> LoadUrdfString(const std::string& xml, const std::string& source_name,
                                  const UrdfOptions& options) {
  const long long joints = CountJointTags(xml);
  if (joints > kMaxJoints) {
    return Expected<Skeleton>::Error(source_name + ": " + std::to_string(joints) +
                                     " <joint> elements: more than the " +
                                     std::to_string(kMaxJoints) + " ikopt loads");
  }
  Expected<Skeleton> result = Expected<Skeleton>::Error(source_name + ": not loaded");
  std::lock_guard<std::mutex> lock(UrdfParseMutex());
  const auto work = [&] {
    urdf::ModelInterfaceSharedPtr model;
    std::string messages;
    UrdfMessageCollector handler;
    console_bridge::useOutputHandler(&handler);
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      handler.messages += std::string(handler.messages.empty() ? "" : "; ") + e.what();
      model.reset();
    }
    console_bridge::restorePreviousOutputHandler();
    messages = handler.messages;
    if (!model) {
      result = Expected<Skeleton>::Error(source_name + ": not a valid URDF" +
                                         (messages.empty() ? "" : " (" + messages + ")"));
      return;
    }
    try {
      result = Convert(*model, source_name, options);
    } catch (const std::exception& e) {
      result = Expected<Skeleton>::Error(source_name + ": " + e.what());
    }
    model.reset();  // urdfdom's recursive destruction, on this stack too
  };
  const size_t stack = kStackBase + static_cast<size_t>(joints) * kStackPerJoint;
  if (!RunWithStack(stack, work)) {
    return Expected<Skeleton>::Error(source_name + ": cannot start the parser thread (" +
                                     std::to_string(stack >> 20) + " MiB stack)");
  }
  return result;
}

Expected<Skeleton> LoadUrdfFile(const std::string& path, const UrdfOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Expected<Skeleton>::Error(path + ": cannot open file");
  // One copy of the text (a stringstream and its str() copies held it up to three times: 40 MB
  // each for a 200 000-joint chain).
  std::string xml;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size >= 0) {
    in.seekg(0, std::ios::beg);
    xml.resize(static_cast<size_t>(size));
    in.read(&xml[0], size);
    xml.resize(static_cast<size_t>(in.gcount()));
  } else {  // not seekable (a pipe): read it as a stream
    in.clear();
    std::ostringstream ss;
    ss << in.rdbuf();
    xml = ss.str();
  }
  if (xml.empty()) return Expected<Skeleton>::Error(path + ": empty file");
  return LoadUrdfString(xml, path, options);
}

Skeleton LoadDefaultModel(const UrdfOptions& options) {
  auto sk = LoadUrdfString(DefaultModelUrdf(), "<embedded panda.urdf>", options);
  return std::move(sk).value();
}

}  // namespace ikopt
