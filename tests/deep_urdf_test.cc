// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Deep serial chains from a URDF generator (the bad input of a user who tries ikopt on a very
// big model): urdfdom walks the tree recursively, and a 200 000-joint chain used to overflow the
// stack (SIGSEGV inside urdfdom). The loader parses on a thread whose stack grows with the
// model (io/urdf_loader.cc), so the chain loads, whatever the caller's own stack; a text with
// more joints than the loader takes gets a one-line error.
#include <gtest/gtest.h>
#include <pthread.h>

#include <string>

#include "io/urdf_loader.h"
#include "skeleton/kinematics.h"

namespace ikopt {
namespace {

// A serial chain of n revolute joints, 1 cm apart, axes alternating y / z.
std::string DeepChainUrdf(int n) {
  std::string s = "<robot name=\"chain" + std::to_string(n) + "\">\n<link name=\"l0\"/>\n";
  s.reserve(static_cast<size_t>(n) * 220);
  for (int i = 1; i <= n; ++i) {
    const std::string a = std::to_string(i - 1), b = std::to_string(i);
    s += "<link name=\"l" + b + "\"/><joint name=\"j" + b + "\" type=\"revolute\"><parent link=\"l" +
         a + "\"/><child link=\"l" + b + "\"/><origin xyz=\"0 0 0.01\"/><axis xyz=\"0 " +
         (i % 2 ? "1 0" : "0 1") +
         "\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n";
  }
  return s + "</robot>\n";
}

TEST(DeepUrdf, TwoHundredThousandJointsLoad) {
  const int n = 200000;
  const Expected<Skeleton> sk = LoadUrdfString(DeepChainUrdf(n), "chain.urdf");
  ASSERT_TRUE(sk.ok()) << sk.error();
  EXPECT_EQ(sk->num_dofs(), n);
  // The tip is where the chain says: 2000 m straight up at q = 0.
  Kinematics kin(*sk);
  kin.Update(Eigen::VectorXd::Zero(n));
  const FrameId tip = sk->GetFrame("l" + std::to_string(n));
  EXPECT_NEAR(kin.FramePose(tip).translation().z(), 0.01 * n, 1e-6);
}

// Runs LoadUrdfString on a thread with a 256 KiB stack.
struct SmallStackLoad {
  std::string xml;
  bool ok = false;
  int dofs = 0;
  std::string error;
};

TEST(DeepUrdf, LoadsFromACallerWithASmallStack) {
  SmallStackLoad job;
  job.xml = DeepChainUrdf(30000);
  pthread_attr_t attr;
  ASSERT_EQ(pthread_attr_init(&attr), 0);
  ASSERT_EQ(pthread_attr_setstacksize(&attr, 256 * 1024), 0);
  pthread_t thread;
  auto body = [](void* arg) -> void* {
    auto* j = static_cast<SmallStackLoad*>(arg);
    const Expected<Skeleton> sk = LoadUrdfString(j->xml, "chain.urdf");
    j->ok = sk.ok();
    if (sk.ok()) j->dofs = sk->num_dofs();
    if (!sk.ok()) j->error = sk.error();
    return nullptr;
  };
  ASSERT_EQ(pthread_create(&thread, &attr, body, &job), 0);
  pthread_attr_destroy(&attr);
  pthread_join(thread, nullptr);
  ASSERT_TRUE(job.ok) << job.error;
  EXPECT_EQ(job.dofs, 30000);
}

TEST(DeepUrdf, MoreJointsThanTheLoaderTakesIsAOneLineError) {
  std::string xml = "<robot name=\"huge\">";
  for (int i = 0; i < 1000001; ++i) xml += "<joint/>";
  xml += "</robot>";
  const Expected<Skeleton> sk = LoadUrdfString(xml, "huge.urdf");
  ASSERT_FALSE(sk.ok());
  EXPECT_EQ(sk.error(), "huge.urdf: 1000001 <joint> elements: more than the 1000000 ikopt loads");
}

}  // namespace
}  // namespace ikopt
