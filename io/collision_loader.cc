// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/collision_loader.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "collision/mesh_hull.h"
#include "io/urdfdom_common.h"

namespace ikopt {
namespace {

namespace fs = std::filesystem;

bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

Expected<bool> ApplySrdf(const std::string& path, const Skeleton& skeleton,
                         const CollisionModel& model, AllowedCollisionMatrix* acm) {
  TiXmlDocument doc;
  if (!doc.LoadFile(path.c_str())) {
    const std::string line =
        doc.ErrorRow() > 0 ? ", line " + std::to_string(doc.ErrorRow()) : std::string();
    return Expected<bool>::Error(path + ": cannot read SRDF (" + doc.ErrorDesc() + line + ")");
  }
  const TiXmlElement* root = doc.RootElement();
  if (!root || std::string(root->Value()) != "robot") {
    return Expected<bool>::Error(path + ": SRDF root element must be <robot>");
  }
  for (const TiXmlElement* e = root->FirstChildElement("disable_collisions"); e;
       e = e->NextSiblingElement("disable_collisions")) {
    const char* l1 = e->Attribute("link1");
    const char* l2 = e->Attribute("link2");
    if (!l1 || !l2) {
      return Expected<bool>::Error(path + ": line " + std::to_string(e->Row()) +
                                   ": <disable_collisions> needs link1 and link2");
    }
    for (const char* l : {l1, l2}) {
      if (!skeleton.FindFrame(l)) {
        return Expected<bool>::Error(path + ": line " + std::to_string(e->Row()) +
                                     ": unknown link '" + l + "'");
      }
    }
    const auto a = model.Find(l1), b = model.Find(l2);
    if (a && b && *a != *b) acm->Disable(*a, *b, DisableReason::kSrdf);
  }
  return true;
}

// urdfdom knows sphere, box, cylinder and mesh and drops any other <geometry> child silently;
// this reads <capsule radius length> (length: the core segment, as SDF and Drake define it)
// itself, and reports other unknown shapes as warnings rather than dropping them unseen.
struct ExtraShape {
  std::string link;
  PlacedShape shape;
};

Expected<std::vector<ExtraShape>> ReadCapsules(const std::string& xml, const std::string& source,
                                               std::vector<std::string>* warnings) {
  using Result = Expected<std::vector<ExtraShape>>;
  std::vector<ExtraShape> out;
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error() || !doc.RootElement()) return out;  // urdfdom has reported it already
  auto numbers = [](const char* text, int n, double* v) {
    if (!text) return true;
    std::istringstream in(text);
    for (int i = 0; i < n; ++i) {
      if (!(in >> v[i])) return false;
    }
    return true;
  };
  for (const TiXmlElement* link = doc.RootElement()->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    if (!name) continue;
    for (const TiXmlElement* c = link->FirstChildElement("collision"); c;
         c = c->NextSiblingElement("collision")) {
      const TiXmlElement* g = c->FirstChildElement("geometry");
      const TiXmlElement* shape = g ? g->FirstChildElement() : nullptr;
      if (!shape) continue;
      const std::string type = shape->Value();
      if (type == "sphere" || type == "box" || type == "cylinder" || type == "mesh") continue;
      const std::string where = source + ": link '" + name + "': line " +
                                std::to_string(shape->Row()) + ": <" + type + ">";
      if (type != "capsule") {
        warnings->push_back(where + ": unsupported collision geometry, ignored");
        continue;
      }
      double r = 0.0, len = 0.0;
      if (!numbers(shape->Attribute("radius"), 1, &r) ||
          !numbers(shape->Attribute("length"), 1, &len) || !shape->Attribute("radius") ||
          !shape->Attribute("length")) {
        return Result::Error(where + ": needs numeric radius and length");
      }
      ExtraShape e;
      e.link = name;
      e.shape.source = "capsule";
      double xyz[3] = {0, 0, 0}, rpy[3] = {0, 0, 0};
      if (const TiXmlElement* o = c->FirstChildElement("origin")) {
        if (!numbers(o->Attribute("xyz"), 3, xyz) || !numbers(o->Attribute("rpy"), 3, rpy)) {
          return Result::Error(where + ": <origin> needs 3 numbers in xyz and rpy");
        }
      }
      e.shape.X_LS.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
      e.shape.X_LS.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
      if (!e.shape.X_LS.matrix().allFinite()) return Result::Error(where + ": origin not finite");
      try {
        e.shape.shape = Shape::Capsule(r, len);
      } catch (const std::invalid_argument& ex) {
        return Result::Error(where + ": " + ex.what());
      }
      out.push_back(e);
    }
  }
  return out;
}

}  // namespace

std::vector<std::string> PackagePathsWithEnvironment(
    const std::vector<std::string>& explicit_paths) {
  std::vector<std::string> out = explicit_paths;
  if (const char* env = std::getenv("IKOPT_PACKAGE_PATH")) {
    std::stringstream ss(env);
    std::string dir;
    while (std::getline(ss, dir, ':')) {
      if (!dir.empty()) out.push_back(dir);
    }
  }
  return out;
}

Expected<std::string> ResolveMeshPath(const std::string& uri, const std::string& base_dir,
                                      const std::vector<std::string>& package_paths) {
  std::vector<std::string> tried;
  auto attempt = [&](const fs::path& p) {
    tried.push_back(p.string());
    return IsFile(p);
  };
  const std::string kPackage = "package://", kFile = "file://";
  if (uri.rfind(kPackage, 0) == 0) {
    const std::string tail = uri.substr(kPackage.size());
    const auto slash = tail.find('/');
    const std::string name = slash == std::string::npos ? tail : tail.substr(0, slash);
    const std::string rest = slash == std::string::npos ? "" : tail.substr(slash + 1);
    for (const auto& dir : package_paths) {
      if (attempt(fs::path(dir) / name / rest)) return tried.back();
      if (attempt(fs::path(dir) / rest)) return tried.back();
    }
    // The URDF's folder plus the longest suffix of REST that exists there.
    fs::path suffix;
    std::vector<std::string> parts;
    for (const auto& part : fs::path(rest)) parts.push_back(part.string());
    for (size_t first = 0; first < parts.size(); ++first) {
      fs::path p;
      for (size_t k = first; k < parts.size(); ++k) p /= parts[k];
      if (attempt(fs::path(base_dir) / p)) return tried.back();
    }
  } else if (uri.rfind(kFile, 0) == 0) {
    if (attempt(fs::path(uri.substr(kFile.size())))) return tried.back();
  } else {
    const fs::path p(uri);
    if (attempt(p.is_absolute() ? p : fs::path(base_dir) / p)) return tried.back();
  }
  std::string list;
  for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t;
  return Expected<std::string>::Error("mesh '" + uri + "' not found (tried: " + list + ")");
}

Expected<CollisionSetup> LoadUrdfCollisionString(const std::string& xml,
                                                 const std::string& source_name,
                                                 const std::string& base_dir,
                                                 const Skeleton& skeleton,
                                                 const CollisionLoadOptions& options) {
  using Result = Expected<CollisionSetup>;
  urdf::ModelInterfaceSharedPtr urdf_model;
  std::string messages;
  {
    std::lock_guard<std::mutex> lock(UrdfParseMutex());
    UrdfMessageCollector handler;
    console_bridge::useOutputHandler(&handler);
    try {
      urdf_model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      handler.messages += e.what();
      urdf_model.reset();
    }
    console_bridge::restorePreviousOutputHandler();
    messages = handler.messages;
  }
  if (!urdf_model) {
    return Result::Error(source_name + ": not a valid URDF" +
                         (messages.empty() ? "" : " (" + messages + ")"));
  }
  const auto packages = PackagePathsWithEnvironment(options.package_paths);
  auto model = std::make_shared<CollisionModel>();
  CollisionSetup setup;
  std::map<std::string, Shape> mesh_cache;  // resolved path + scale -> hull
  // Links in skeleton frame order, so the model's order follows the tree.
  for (int f = 0; f < skeleton.num_frames(); ++f) {
    const FrameInfo& info = skeleton.frame(FrameId{f});
    if (!info.is_link) continue;
    const auto it = urdf_model->links_.find(info.name);
    if (it == urdf_model->links_.end()) continue;  // e.g. an added floating-base world link
    const urdf::LinkSharedPtr& link = it->second;
    const std::string where = source_name + ": link '" + info.name + "'";
    for (const auto& collision : link->collision_array) {
      if (!collision || !collision->geometry) continue;
      PlacedShape placed;
      placed.X_LS = UrdfPoseToIsometry(collision->origin);
      if (!placed.X_LS.matrix().allFinite()) {
        return Result::Error(where + ": <collision><origin> not finite");
      }
      try {
        switch (collision->geometry->type) {
          case urdf::Geometry::SPHERE: {
            const auto& g = static_cast<const urdf::Sphere&>(*collision->geometry);
            placed.shape = Shape::Sphere(g.radius);
            placed.source = "sphere";
            break;
          }
          case urdf::Geometry::BOX: {
            const auto& g = static_cast<const urdf::Box&>(*collision->geometry);
            placed.shape = Shape::Box(Eigen::Vector3d(g.dim.x, g.dim.y, g.dim.z));
            placed.source = "box";
            break;
          }
          case urdf::Geometry::CYLINDER: {
            const auto& g = static_cast<const urdf::Cylinder&>(*collision->geometry);
            placed.shape = Shape::Cylinder(g.radius, g.length);
            placed.source = "cylinder";
            break;
          }
          case urdf::Geometry::MESH: {
            const auto& g = static_cast<const urdf::Mesh&>(*collision->geometry);
            const auto path = ResolveMeshPath(g.filename, base_dir, packages);
            if (!path.ok()) {
              if (options.ignore_missing_meshes) {
                setup.warnings.push_back(where + ": " + path.error() + "; no geometry from it");
                continue;
              }
              return Result::Error(where + ": " + path.error());
            }
            const Eigen::Vector3d scale(g.scale.x, g.scale.y, g.scale.z);
            std::ostringstream key;
            key.precision(17);
            key << *path << "|" << scale.transpose();
            auto cached = mesh_cache.find(key.str());
            if (cached == mesh_cache.end()) {
              auto hull = LoadMeshHull(*path, scale);
              if (!hull.ok()) return Result::Error(where + ": " + hull.error());
              cached = mesh_cache.emplace(key.str(), *hull).first;
            }
            placed.shape = cached->second;
            placed.source = *path;
            break;
          }
        }
      } catch (const std::invalid_argument& e) {
        return Result::Error(where + ": " + e.what());
      }
      model->AddShape(info.name, FrameId{f}, placed);
    }
  }
  const auto capsules = ReadCapsules(xml, source_name, &setup.warnings);
  if (!capsules.ok()) return Result::Error(capsules.error());
  for (const ExtraShape& e : *capsules) {
    const auto f = skeleton.FindFrame(e.link);
    if (f && skeleton.frame(*f).is_link) model->AddShape(e.link, *f, e.shape);
  }
  setup.allowed = ComputeAllowedCollisions(skeleton, *model, options.pairs);
  if (!options.srdf_path.empty()) {
    const auto ok = ApplySrdf(options.srdf_path, skeleton, *model, &setup.allowed);
    if (!ok.ok()) return Result::Error(ok.error());
  }
  for (const auto& [l1, l2] : options.ignore_pairs) {
    for (const auto& l : {l1, l2}) {
      if (!skeleton.FindFrame(l)) {
        return Result::Error(source_name + ": ignore_pairs: unknown link '" + l + "'");
      }
    }
    const auto a = model->Find(l1), b = model->Find(l2);
    if (a && b && *a != *b) setup.allowed.Disable(*a, *b, DisableReason::kUser);
  }
  setup.model = std::move(model);
  return setup;
}

Expected<CollisionSetup> LoadUrdfCollision(const std::string& path, const Skeleton& skeleton,
                                           const CollisionLoadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Expected<CollisionSetup>::Error(path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string base = fs::path(path).parent_path().string();
  return LoadUrdfCollisionString(ss.str(), path, base.empty() ? "." : base, skeleton, options);
}

}  // namespace ikopt
