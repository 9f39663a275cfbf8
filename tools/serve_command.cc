// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// `ikopt serve [--model FILE] [--goals FILE.json] [--port 8080] [--host 127.0.0.1]`: the viewer
// page live on a local HTTP server (cpp-httplib; docs/viewer.md):
//   GET  /        the page of `ikopt view` for the model and goals, with a transform gizmo on
//                 every position / pose / aim target: dragging it posts to /solve
//   GET  /model   the scene JSON the page draws (tools/view_scene.h)
//   POST /solve   {"targets": {"<goal name>": [x, y, z] | {"position": [x, y, z],
//                 "quaternion_xyzw": [x, y, z, w]}}, "seed": {"joints": {...}} (optional)}
//                 -> {"status", "converged", "q": {dof: value}, "errors": [{"name", "type",
//                 "position_error", "rotation_error", "other_error", "satisfied"}], "time_s",
//                 "iterations", "poses": [7 numbers per node]}
// Every error is a JSON {"error": "<one line>"}: 400 for a body over 1 MiB, bad JSON, an unknown
// goal or a bad value (the goal-file reader's message), 404 for an unknown path.
//
// Each request builds its own Problem from the goal file's text with the new targets (the same
// reader as `ikopt solve`) and its own solver: requests share only the immutable skeleton and
// collision model, so concurrent requests are independent. A solve runs under the goal file's
// budgets (iterations, evaluations, restarts, as in the CLI) and a wall-clock cap of
// kServeTimeLimit, so no request can hold a worker for long.
#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "io/goal_file.h"
#include "solver/solver.h"
#include "tools/cli_support.h"
#include "tools/commands.h"
#include "tools/view_bundle.h"
#include "tools/view_command.h"
#include "tools/view_scene.h"

#ifdef IKOPT_HAVE_HTTPLIB
#include <httplib.h>
#endif

namespace ikopt::cli {
namespace {

constexpr std::size_t kMaxBody = 1 << 20;  // bytes
constexpr double kServeTimeLimit = 1.0;    // s, wall clock, per solve

struct ServeCliOptions {
  ModelOptions model;
  std::vector<std::string> package_paths;
  std::string goals_path;
  std::string host = "127.0.0.1";
  int port = 8080;
  int threads = 16;  // workers; each keep-alive connection holds one while it is open
};

using nlohmann::json;

#ifdef IKOPT_HAVE_HTTPLIB

// What every request reads; immutable after start-up.
struct ServeState {
  std::shared_ptr<const Skeleton> model;
  ViewModel view;
  json goal_json;  // the goal file as read (targets replaced per request)
  std::string goals_path;
  GoalFileOptions goal_options;
  std::string page;
  std::string scene_text;
};

// A 4xx answer with one line.
struct RequestError {
  int status;
  std::string message;
};

std::string GoalName(const json& goal, std::size_t index) {
  if (goal.is_object() && goal.contains("name") && goal["name"].is_string()) {
    return goal["name"].get<std::string>();
  }
  const std::string type = goal.is_object() && goal.contains("type") && goal["type"].is_string()
                               ? goal["type"].get<std::string>()
                               : "goal";
  return type + "#" + std::to_string(index);
}

// The goal file with the request's targets in place of the file's.
json WithTargets(const ServeState& s, const json& targets) {
  if (!targets.is_object())
    throw RequestError{400, "targets: expected an object {\"goal\": target}"};
  json file = s.goal_json;
  json& goals = file["goals"];
  for (auto it = targets.begin(); it != targets.end(); ++it) {
    bool found = false;
    std::string known;
    for (std::size_t i = 0; i < goals.size(); ++i) {
      const std::string name = GoalName(goals[i], i);
      known += (known.empty() ? "" : ", ") + name;
      if (name != it.key()) continue;
      found = true;
      const std::string type = goals[i].value("type", std::string());
      const json& t = it.value();
      if (type == "position" || type == "aim") {
        goals[i]["target"] = t.is_object() && t.contains("position") ? t["position"] : t;
      } else if (type == "pose") {
        json target = goals[i]["target"];
        if (t.is_array()) {
          target["position"] = t;
        } else if (t.is_object()) {
          for (auto f = t.begin(); f != t.end(); ++f) {
            if (f.key() == "quaternion_xyzw" || f.key() == "rpy" || f.key() == "matrix") {
              target.erase("quaternion_xyzw");
              target.erase("rpy");
              target.erase("matrix");
            }
          }
          for (auto f = t.begin(); f != t.end(); ++f) target[f.key()] = f.value();
        } else {
          throw RequestError{400,
                             "targets." + it.key() + ": expected [x, y, z] or {\"position\": ...}"};
        }
        goals[i]["target"] = target;
      } else {
        throw RequestError{400, "targets." + it.key() + ": goal of type '" + type +
                                    "' has no draggable target (position, pose, aim)"};
      }
    }
    if (!found) {
      throw RequestError{400, "targets." + it.key() + ": unknown goal (goals: " + known + ")"};
    }
  }
  return file;
}

json SolveRequest(const ServeState& s, const std::string& body) {
  if (body.size() > kMaxBody) {
    throw RequestError{400, "request body of " + std::to_string(body.size()) +
                                " bytes is over the limit of 1 MiB"};
  }
  if (s.goal_json.is_null()) {
    throw RequestError{400, "no goal file: start ikopt serve with --goals FILE.json"};
  }
  json request;
  try {
    request = json::parse(body);
  } catch (const json::parse_error& e) {
    throw RequestError{400, std::string("bad JSON: ") + OneLine(e.what())};
  }
  if (!request.is_object()) throw RequestError{400, "bad request: expected a JSON object"};
  for (auto it = request.begin(); it != request.end(); ++it) {
    if (it.key() != "targets" && it.key() != "seed") {
      throw RequestError{400, "unknown field '" + it.key() + "' (known: targets, seed)"};
    }
  }
  const json file = request.contains("targets") ? WithTargets(s, request["targets"]) : s.goal_json;
  Expected<GoalFile> read = ParseGoalFile(file.dump(1), "request", s.model, s.goal_options);
  if (!read.ok()) throw RequestError{400, OneLine(read.error())};
  GoalFile& goals = read.value();
  if (request.contains("seed")) {
    Expected<Eigen::VectorXd> seed =
        ParseJointValues(request["seed"].dump(), "seed", *s.model, goals.problem.seed());
    if (!seed.ok()) throw RequestError{400, OneLine(seed.error())};
    goals.problem.set_seed(seed.value());
  }
  std::unique_ptr<Solver> solver = MakeSolver(goals.solver);
  if (!solver) throw RequestError{400, "solver.name " + goals.solver + ": unknown solver"};
  SolverOptions options = goals.options;
  if (options.time_limit_s <= 0.0 || options.time_limit_s > kServeTimeLimit) {
    options.time_limit_s = kServeTimeLimit;
  }
  const SolveResult result = solver->Solve(goals.problem, options);
  json answer;
  answer["status"] = SolveStatusName(result.status);
  answer["converged"] = result.converged();
  answer["message"] = result.message;
  answer["time_s"] = result.time_s;
  answer["iterations"] = result.iterations;
  json q = json::object();
  const Skeleton& sk = *s.model;
  const bool have_q = result.q.size() == sk.num_dofs();
  for (int i = 0; have_q && i < sk.num_dofs(); ++i) q[sk.dof_name(i)] = result.q[i];
  answer["q"] = q;
  json errors = json::array();
  for (const TermReport& t : result.terms) {
    errors.push_back({{"name", t.name},
                      {"type", t.type},
                      {"position_error", t.error.position},
                      {"rotation_error", t.error.rotation},
                      {"other_error", t.error.other},
                      {"satisfied", t.satisfied},
                      {"preference", t.preference}});
  }
  answer["errors"] = errors;
  answer["poses"] = have_q ? json(PosesAt(sk, result.q)) : json::array();
  return answer;
}

void SetError(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(json{{"error", message}}.dump() + "\n", "application/json");
}

httplib::Server* g_server = nullptr;
extern "C" void StopServer(int) {
  if (g_server) g_server->stop();
}

void RunServe(const ServeCliOptions& opt) {
  if (!ViewerBundleAvailable()) throw CommandError(kViewerMissingMessage);
  if (opt.port < 0 || opt.port > 65535) {
    throw CommandError("--port " + std::to_string(opt.port) +
                       ": expected 0..65535 (0: any free port)");
  }
  auto state = std::make_shared<ServeState>();
  state->model = LoadModel(opt.model);
  const Skeleton& sk = *state->model;
  state->view = LoadViewModel(opt.model, sk, opt.package_paths,
                              !opt.goals_path.empty() && GoalFileNeedsCollision(opt.goals_path));
  state->goal_options.collision_model = state->view.collision;
  state->goal_options.allowed = state->view.allowed;
  state->goals_path = opt.goals_path;
  Eigen::VectorXd q =
      sk.ZeroConfiguration().cwiseMax(sk.lower_limits()).cwiseMin(sk.upper_limits());
  json markers = json::array();
  if (!opt.goals_path.empty()) {
    Expected<GoalFile> read = ReadGoalFile(opt.goals_path, state->model, state->goal_options);
    if (!read.ok()) throw CommandError("--goals " + OneLine(read.error()));
    std::ifstream in(opt.goals_path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    try {
      state->goal_json = json::parse(text.str(), nullptr, true, true);
    } catch (const json::exception& e) {
      throw CommandError("--goals " + opt.goals_path + ": " + OneLine(e.what()));
    }
    q = read->problem.seed();
    markers = ProblemMarkersJson(read->problem, q, true);
  }
  const std::size_t slash = opt.model.path.find_last_of('/');
  json scene = SceneHeader(
      "ikopt serve: " + (opt.model.path.empty()
                             ? sk.name() + " (embedded)"
                             : opt.model.path.substr(slash == std::string::npos ? 0 : slash + 1)),
      "z", 1.0 / 30.0);
  scene["subtitle"] = "drag a target: the robot follows (POST /solve)";
  scene["figures"].push_back(RobotFigure(state->view, {PosesAt(sk, q)}));
  scene["markers"] = markers;
  scene["live"] = {{"solve", "/solve"}};
  state->scene_text = scene.dump();
  state->page = ViewerPageHtml(scene);

  httplib::Server server;
  if (opt.threads < 1 || opt.threads > 1024) {
    throw CommandError("--threads " + std::to_string(opt.threads) + ": expected 1..1024");
  }
  const int threads = opt.threads;
  server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  server.set_payload_max_length(kMaxBody);
  server.set_read_timeout(5, 0);
  server.set_write_timeout(5, 0);
  server.set_keep_alive_timeout(2);  // an idle connection frees its worker after 2 s
  server.set_tcp_nodelay(true);      // small answers leave at once (no Nagle delay)
  server.set_keep_alive_max_count(100000);
  server.Get("/", [state](const httplib::Request&, httplib::Response& res) {
    res.set_content(state->page, "text/html; charset=utf-8");
  });
  server.Get("/favicon.ico", [](const httplib::Request&, httplib::Response& res) {
    res.status = 204;  // no icon; answered so that browsers log no error
  });
  server.Get("/model", [state](const httplib::Request&, httplib::Response& res) {
    res.set_content(state->scene_text, "application/json");
  });
  server.Post("/solve", [state](const httplib::Request& req, httplib::Response& res) {
    try {
      res.set_content(SolveRequest(*state, req.body).dump() + "\n", "application/json");
    } catch (const RequestError& e) {
      SetError(res, e.status, e.message);
    } catch (const std::exception& e) {
      SetError(res, 500, std::string("internal error: ") + OneLine(e.what()));
    }
  });
  // Errors httplib raises itself (a body over the limit: 413; unknown path: 404) become the
  // same one-line JSON; an oversized body is a bad request (400) like any other.
  server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty() || res.status == 204) return;
    if (res.status == 413) {
      SetError(res, 400, "request body over the limit of 1 MiB");
    } else if (res.status == 404) {
      SetError(res, 404, "unknown path " + req.path + " (GET /, GET /model, POST /solve)");
    } else {
      SetError(res, res.status, "bad request (HTTP " + std::to_string(res.status) + ")");
    }
  });
  int port = opt.port;
  if (port == 0) {
    port = server.bind_to_any_port(opt.host);
  } else if (!server.bind_to_port(opt.host, port)) {
    port = -1;
  }
  if (port < 0) {
    throw CommandError("--host " + opt.host + " --port " + std::to_string(opt.port) +
                       ": cannot listen (address in use or not local)");
  }
  std::cout << "ikopt serve: " << state->view.label << ", " << sk.num_dofs() << " DOF, goals "
            << (opt.goals_path.empty() ? "none" : opt.goals_path) << ", " << threads
            << " threads\nlistening on http://" << opt.host << ":" << port << "/" << std::endl;
  g_server = &server;
  std::signal(SIGINT, StopServer);
  std::signal(SIGTERM, StopServer);
  const bool ok = server.listen_after_bind();
  g_server = nullptr;
  if (!ok) throw CommandError("serve: the server stopped with an error");
  std::cout << "ikopt serve: stopped" << std::endl;
}

#else

void RunServe(const ServeCliOptions&) {
  throw CommandError(
      "serve: this ikopt was built without cpp-httplib (install libcpp-httplib-dev, then "
      "cmake again)");
}

#endif

}  // namespace

void AddServeCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "serve", "Serve the 3D page on a local HTTP server: drag a goal target, the robot follows");
  cmd->footer(
      "GET / (the page), GET /model (the scene JSON), POST /solve ({\"targets\": {goal: "
      "[x,y,z]}})\n"
      "-> q, status, errors, time. Binds to 127.0.0.1 unless --host says otherwise. Bodies over\n"
      "1 MiB, bad JSON and unknown goals are answered 400 with one line; each solve has the goal\n"
      "file's budgets and at most 1 s. Stops on SIGINT / SIGTERM.\n"
      "Example: ikopt serve --goals data/goals/panda_reach.json --port 8080");
  auto opt = std::make_shared<ServeCliOptions>();
  AddModelOptions(*cmd, &opt->model);
  cmd->add_option("--package-path", opt->package_paths,
                  "directory to resolve package:// meshes (repeatable; also IKOPT_PACKAGE_PATH)")
      ->type_name("DIR");
  cmd->add_option("--goals", opt->goals_path, "goal file (docs/goals.md) whose targets are dragged")
      ->type_name("FILE.json");
  cmd->add_option("--port", opt->port, "TCP port (0: any free port, printed at start)")
      ->type_name("P");
  cmd->add_option("--host", opt->host, "address to bind (default 127.0.0.1: this machine only)")
      ->type_name("ADDR");
  cmd->add_option(
         "--threads", opt->threads,
         "worker threads (default 16; an open keep-alive connection holds one, so more connections "
         "than workers wait)")
      ->type_name("N");
  cmd->callback([opt] { RunServe(*opt); });
}

}  // namespace ikopt::cli
