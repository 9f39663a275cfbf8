// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// serve_load: a bounded load test of `ikopt serve` (docs/viewer.md, docs/benchmarks.md).
//
//   serve_load --ikopt BIN [--model FILE] --goals FILE.json --goal NAME [--requests 20000]
//              [--connections 8] [--bad-every 50] [--spread 0.1] [--max-seconds 300]
//              [--json OUT.json]
//
// Starts `BIN serve --port 0` on 127.0.0.1 itself (reads the port from its first lines), then
// sends --requests POST /solve requests over --connections keep-alive connections (one thread
// each): goal NAME's target moved uniformly within ±spread m of the file's target (seeded, so the
// run is repeatable). Every --bad-every-th request is malformed instead, in turn: bad JSON, an
// unknown goal, a body over 1 MiB; each must be answered 400 with an {"error": ...} line. A good
// request must be answered 200 with a status. Stops after the requests or --max-seconds, then
// checks that the server still answers GET /model and a solve, stops it with SIGTERM and checks
// that it exits 0. Prints a table; --json writes the figures. Exit 0 only if no request failed.
#include <httplib.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string ikopt, model, goals, goal, json_out;
  int requests = 20000, connections = 8, bad_every = 50;
  double spread = 0.1, max_seconds = 300;
};

[[noreturn]] void Usage(const std::string& why) {
  std::cerr << "serve_load: " << why << "\n";
  std::exit(2);
}

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; i += 2) {
    const std::string k = argv[i];
    if (i + 1 >= argc) Usage(k + ": missing value");
    const std::string v = argv[i + 1];
    if (k == "--ikopt")
      o.ikopt = v;
    else if (k == "--model")
      o.model = v;
    else if (k == "--goals")
      o.goals = v;
    else if (k == "--goal")
      o.goal = v;
    else if (k == "--json")
      o.json_out = v;
    else if (k == "--requests")
      o.requests = std::stoi(v);
    else if (k == "--connections")
      o.connections = std::stoi(v);
    else if (k == "--bad-every")
      o.bad_every = std::stoi(v);
    else if (k == "--spread")
      o.spread = std::stod(v);
    else if (k == "--max-seconds")
      o.max_seconds = std::stod(v);
    else
      Usage("unknown option " + k);
  }
  if (o.ikopt.empty() || o.goals.empty() || o.goal.empty())
    Usage("--ikopt, --goals and --goal are required");
  if (o.requests < 1 || o.connections < 1) Usage("--requests and --connections must be >= 1");
  return o;
}

// The server process: started with its stdout on a pipe; the port is read from it.
struct Server {
  pid_t pid = -1;
  int port = -1;
};

Server Start(const Options& o) {
  int out[2];
  if (pipe(out) != 0) Usage("pipe failed");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_addclose(&fa, out[0]);
  std::vector<std::string> args = {o.ikopt,  "serve", "--goals", o.goals,
                                   "--port", "0",     "--host",  "127.0.0.1"};
  if (!o.model.empty()) {
    args.push_back("--model");
    args.push_back(o.model);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  Server s;
  const int spawned = posix_spawn(&s.pid, o.ikopt.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);  // its storage is ours (LeakSanitizer found it)
  if (spawned != 0) Usage("cannot start " + o.ikopt);
  close(out[1]);
  std::string text;
  char buf[256];
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (Clock::now() < deadline) {
    const ssize_t n = read(out[0], buf, sizeof buf);
    if (n <= 0) break;
    text.append(buf, n);
    const std::size_t at = text.find("127.0.0.1:");
    if (at != std::string::npos && text.find('/', at) != std::string::npos) {
      s.port = std::stoi(text.substr(at + 10));
      break;
    }
  }
  if (s.port < 0) {
    kill(s.pid, SIGKILL);
    Usage("the server did not say its port: " + text);
  }
  // Keep draining its stdout so that it never blocks on a full pipe.
  std::thread([fd = out[0]] {
    char b[256];
    while (read(fd, b, sizeof b) > 0) {
    }
    close(fd);
  }).detach();
  return s;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t k = static_cast<std::size_t>(std::ceil(p / 100.0 * v.size()));
  return v[std::min(v.size() - 1, k > 0 ? k - 1 : 0)];
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = Parse(argc, argv);
  std::ifstream in(o.goals);
  std::stringstream ss;
  ss << in.rdbuf();
  const json file = json::parse(ss.str(), nullptr, false, true);
  if (file.is_discarded() || !file.contains("goals")) Usage(o.goals + ": not a goal file");
  json nominal;
  for (const json& g : file["goals"]) {
    if (g.value("name", std::string()) == o.goal) nominal = g["target"];
  }
  if (nominal.is_null()) Usage("--goal " + o.goal + ": no such goal with a target in " + o.goals);
  const json p0 = nominal.is_array() ? nominal : nominal["position"];

  const Server server = Start(o);
  const std::string big(std::size_t{1} << 20 | 4096, ' ');
  std::atomic<int> next{0};
  std::atomic<int> failed{0};
  std::mutex mu;
  std::vector<double> latency_ms;
  std::vector<std::string> failures;
  int good = 0, bad = 0, converged = 0;
  const auto start = Clock::now();
  const auto stop_at = start + std::chrono::duration<double>(o.max_seconds);
  auto worker = [&](int id) {
    httplib::Client client("127.0.0.1", server.port);
    client.set_keep_alive(true);
    client.set_tcp_nodelay(true);
    client.set_read_timeout(10, 0);
    client.set_write_timeout(10, 0);
    std::mt19937_64 rng(1234 + id);
    std::uniform_real_distribution<double> u(-o.spread, o.spread);
    std::vector<double> mine;
    int my_good = 0, my_bad = 0, my_converged = 0;
    for (int i = next++; i < o.requests && Clock::now() < stop_at; i = next++) {
      const bool malformed = o.bad_every > 0 && i % o.bad_every == o.bad_every - 1;
      std::string body;
      int kind = (i / std::max(1, o.bad_every)) % 3;
      if (malformed) {
        if (kind == 0) body = "{\"targets\": {\"" + o.goal + "\": [0.1, 0.2";
        if (kind == 1) body = "{\"targets\": {\"no_such_goal\": [0.1, 0.2, 0.3]}}";
        if (kind == 2) body = big;
      } else {
        json t = json::array({p0[0].get<double>() + u(rng), p0[1].get<double>() + u(rng),
                              p0[2].get<double>() + u(rng)});
        body = json{{"targets", {{o.goal, t}}}}.dump();
      }
      const auto t0 = Clock::now();
      auto res = client.Post("/solve", body, "application/json");
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      std::string why;
      if (!res) {
        why = "no answer (" + httplib::to_string(res.error()) + ")";
      } else if (malformed) {
        const json a = json::parse(res->body, nullptr, false);
        if (res->status != 400 || a.is_discarded() || !a.contains("error") ||
            res->body.find('\n') != res->body.size() - 1) {
          why = "malformed request #" + std::to_string(kind) + " answered " +
                std::to_string(res->status) + ": " + res->body.substr(0, 120);
        }
      } else {
        const json a = json::parse(res->body, nullptr, false);
        if (res->status != 200 || a.is_discarded() || !a.contains("status")) {
          why = "answered " + std::to_string(res->status) + ": " + res->body.substr(0, 120);
        } else {
          mine.push_back(ms);
          my_converged += a["converged"].get<bool>() ? 1 : 0;
        }
      }
      (malformed ? my_bad : my_good) += 1;
      if (!why.empty()) {
        failed++;
        std::lock_guard<std::mutex> lock(mu);
        if (failures.size() < 10) failures.push_back("request " + std::to_string(i) + ": " + why);
      }
    }
    std::lock_guard<std::mutex> lock(mu);
    latency_ms.insert(latency_ms.end(), mine.begin(), mine.end());
    good += my_good;
    bad += my_bad;
    converged += my_converged;
  };
  std::vector<std::thread> threads;
  for (int c = 0; c < o.connections; ++c) threads.emplace_back(worker, c);
  for (std::thread& t : threads) t.join();
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();

  // Still serving?
  httplib::Client after("127.0.0.1", server.port);
  auto model = after.Get("/model");
  auto solve = after.Post("/solve", json{{"targets", {{o.goal, p0}}}}.dump(), "application/json");
  const bool still_serving = model && model->status == 200 && solve && solve->status == 200;
  kill(server.pid, SIGTERM);
  int wstatus = 0;
  waitpid(server.pid, &wstatus, 0);
  const bool clean_exit = WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0;

  const int sent = good + bad;
  json report = {{"requests", sent},
                 {"good", good},
                 {"malformed", bad},
                 {"failed", failed.load()},
                 {"converged", converged},
                 {"connections", o.connections},
                 {"seconds", seconds},
                 {"requests_per_s", sent / seconds},
                 {"p50_ms", Percentile(latency_ms, 50)},
                 {"p99_ms", Percentile(latency_ms, 99)},
                 {"max_ms", Percentile(latency_ms, 100)},
                 {"still_serving", still_serving},
                 {"server_exit_clean", clean_exit},
                 {"failures", failures}};
  std::printf("serve_load: %d requests (%d solves, %d malformed) over %d connections in %.2f s\n",
              sent, good, bad, o.connections, seconds);
  std::printf("  %-28s %d\n", "failed requests", failed.load());
  std::printf("  %-28s %d of %d\n", "solves converged", converged, good);
  std::printf("  %-28s %.1f\n", "requests/s", sent / seconds);
  std::printf("  %-28s %.3f / %.3f / %.3f\n", "solve latency p50/p99/max ms",
              Percentile(latency_ms, 50), Percentile(latency_ms, 99), Percentile(latency_ms, 100));
  std::printf("  %-28s %s\n", "still serving afterwards", still_serving ? "yes" : "NO");
  std::printf("  %-28s %s\n", "server exit on SIGTERM", clean_exit ? "0" : "NOT CLEAN");
  for (const std::string& f : failures) std::printf("  FAILED %s\n", f.c_str());
  if (!o.json_out.empty()) std::ofstream(o.json_out) << report.dump(2) << "\n";
  return failed == 0 && still_serving && clean_exit && sent == o.requests ? 0 : 1;
}
