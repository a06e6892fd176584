#include "app/sweep.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "cases/registry.hpp"
#include "app/runner.hpp"
#include "src/io/case_file.hpp"
#include "src/io/checkpoint.hpp"
#include "src/io/reference_data.hpp"
#include "src/io/run_record.hpp"

extern char** environ;

namespace sphfsi {
namespace fs = std::filesystem;

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, sep);) parts.push_back(part);
  return parts;
}

/// A folder name from the member's settings: key=value joined by "+".
std::string member_name(const Settings& settings) {
  std::string name;
  for (const auto& [k, v] : settings) name += (name.empty() ? "" : "+") + k + "=" + v;
  for (char& c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '=' || c == '+' || c == '.' || c == '-' || c == '_')) c = '_';
  return name.empty() ? "base" : name;
}

/// Appends the Cartesian product of `axes` to `members`, each on top of `base`.
void product(const std::vector<std::pair<std::string, std::vector<std::string>>>& axes, std::size_t k, Settings base,
             std::vector<SweepMember>& members) {
  if (k == axes.size()) {
    members.push_back({member_name(base), base});
    return;
  }
  for (const auto& v : axes[k].second) {
    Settings s = base;
    s.emplace_back(axes[k].first, v);
    product(axes, k + 1, s, members);
  }
}

/// The status of a member folder's run.json ("" if there is none).
std::string member_status(const fs::path& dir) {
  std::ifstream in(dir / "run.json");
  if (!in) return "";
  try {
    return nlohmann::json::parse(in).value("status", "");
  } catch (const std::exception&) {
    return "unreadable run.json";
  }
}

/// MPI rank and size from the launcher's environment (Open MPI, MPICH/PMI), else 0 of 1.
std::pair<int, int> mpi_rank_and_size() {
  for (const auto& [rank, size] : {std::pair{"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"}, std::pair{"PMI_RANK", "PMI_SIZE"}}) {
    const char *r = std::getenv(rank), *n = std::getenv(size);
    if (r && n) return {std::atoi(r), std::max(1, std::atoi(n))};
  }
  return {0, 1};
}

/// Starts `sphfsi run` for one member; its output goes to DIR/NAME/run.log. A member that an
/// earlier sweep left interrupted (or killed: status still `running`) with a checkpoint is
/// resumed from it.
pid_t start_member(const std::string& self, const SweepPlan& plan, const SweepMember& m, const fs::path& dir, int threads) {
  const std::string status = member_status(dir);
  const bool resume = (status == "interrupted" || status == "running") && !checkpoint_files(dir.string()).empty();
  std::vector<std::string> args = {self, "run"};
  if (resume) args.insert(args.end(), {"--resume", dir.string()});
  else args.insert(args.end(), {plan.case_name, "--out", dir.string(), "--overwrite"});
  args.insert(args.end(), {"--quiet", "--no-plot", "--threads", std::to_string(threads)});
  if (!resume)  // a resumed run keeps the parameters it was started with
    for (const auto* settings : {&plan.common, &m.settings})
      for (const auto& [k, v] : *settings) args.insert(args.end(), {"--set", k + "=" + v});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log = (dir / "run.log").string();
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | (resume ? O_APPEND : O_TRUNC), 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  // Its own process group: a Ctrl-C on the terminal reaches the sweep only, which passes it on
  // once (two would end a member before its checkpoint).
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = 0;
  const int err = posix_spawn(&pid, self.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) throw std::runtime_error("cannot start " + self + ": " + std::strerror(err));
  return pid;
}

/// summary.csv: one row per member, its settings, status, wall time and numeric results.
void write_summary(const SweepPlan& plan, const fs::path& out) {
  std::vector<std::string> keys, results;
  std::set<std::string> seen_keys, seen_results;
  std::vector<nlohmann::json> records;
  for (const auto& m : plan.members) {
    for (const auto& [k, v] : m.settings)
      if (seen_keys.insert(k).second) keys.push_back(k);
    nlohmann::json r = nlohmann::json::object();
    std::ifstream in(out / m.name / "run.json");
    if (in) try { r = nlohmann::json::parse(in); } catch (const std::exception&) {}
    if (r.contains("results"))
      for (const auto& [k, v] : r["results"].items())
        if (v.is_number() && seen_results.insert(k).second) results.push_back(k);
    records.push_back(r);
  }
  std::ostringstream csv;
  csv << "member";
  for (const auto& k : keys) csv << "," << k;
  csv << ",status,wall_time_s";
  for (const auto& k : results) csv << "," << k;
  csv << "\n";
  csv.precision(10);
  for (std::size_t i = 0; i < plan.members.size(); ++i) {
    const auto& m = plan.members[i];
    const auto& r = records[i];
    csv << m.name;
    std::map<std::string, std::string> own(m.settings.begin(), m.settings.end());
    for (const auto& k : keys) csv << "," << (own.count(k) ? own[k] : "");
    std::string status = r.value("status", "not run");
    for (char& c : status)
      if (c == ',' || c == '\n') c = ';';
    csv << "," << status << ",";
    if (r.contains("wall_time_s")) csv << r["wall_time_s"].get<double>();
    for (const auto& k : results) {
      csv << ",";
      if (r.contains("results") && r["results"].contains(k) && r["results"][k].is_number()) csv << r["results"][k].get<double>();
    }
    csv << "\n";
  }
  write_file_atomically((out / "summary.csv").string(), csv.str());
}

}  // namespace

SweepPlan grid_plan(const std::string& case_name, const std::vector<std::string>& grid) {
  std::vector<std::pair<std::string, std::vector<std::string>>> axes;
  for (const auto& g : grid) {
    const auto eq = g.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == g.size()) throw InputError("--grid " + g + ": expected key=v1,v2,...");
    axes.emplace_back(g.substr(0, eq), split(g.substr(eq + 1), ','));
  }
  SweepPlan plan{case_name, {}, {}};
  product(axes, 0, {}, plan.members);
  return plan;
}

SweepPlan parse_sweep_text(const std::string& text, const std::string& source) {
  const toml::table table = parse_toml(text, source);
  SweepPlan plan;
  std::vector<std::pair<std::string, std::vector<std::string>>> axes;
  for (const auto& [key, node] : table) {
    const std::string name(key.str());
    if (name == "case") {
      plan.case_name = toml_value_text(node, source + ": case");
    } else if (name == "set" && node.is_table()) {
      for (const auto& [k, v] : *node.as_table()) plan.common.emplace_back(std::string(k.str()), toml_value_text(v, source + ": set." + std::string(k.str())));
    } else if (name == "grid" && node.is_table()) {
      for (const auto& [k, v] : *node.as_table()) {
        const std::string where = source + ": grid." + std::string(k.str());
        if (!v.is_array()) throw InputError(where + ": expected an array of values");
        std::vector<std::string> values;
        for (const auto& e : *v.as_array()) values.push_back(toml_value_text(e, where));
        axes.emplace_back(std::string(k.str()), values);
      }
    } else if (name == "member" && node.is_array_of_tables()) {
      for (const auto& t : *node.as_array()) {
        SweepMember m;
        for (const auto& [k, v] : *t.as_table()) {
          const std::string value = toml_value_text(v, source + ": member." + std::string(k.str()));
          if (k.str() == "name") m.name = value;
          else m.settings.emplace_back(std::string(k.str()), value);
        }
        if (m.name.empty()) m.name = member_name(m.settings);
        plan.members.push_back(m);
      }
    } else {
      throw InputError(source + ": unknown entry '" + name + "' (a sweep file has case, [set], [grid] and [[member]])");
    }
  }
  if (plan.case_name.empty()) throw InputError(source + ": missing `case = \"NAME\"`");
  if (!axes.empty()) product(axes, 0, {}, plan.members);
  if (plan.members.empty()) throw InputError(source + ": no members (give a [grid] or [[member]] tables)");
  return plan;
}

SweepPlan read_sweep_file(const std::string& path) { return parse_sweep_text(read_text_file(path), path); }

std::vector<std::string> preset_names() { return {"gate-stiffness", "gate-thickness"}; }

SweepPlan preset_plan(const std::string& name) {
  if (name == "gate-stiffness") {  // METHOD §6.4, Table 2
    SweepPlan plan{"elastic-gate", {}, {}};
    for (auto& row : read_reference_rows("paper_tables/table2_gate_stiffness.csv"))
      plan.members.push_back({row.at("member"), {{"shear_modulus", row.at("shear_modulus_Pa")}, {"bulk_modulus", row.at("bulk_modulus_Pa")}}});
    return plan;
  }
  if (name == "gate-thickness") return grid_plan("elastic-gate", {"gate_thickness=0.005,0.007,0.01"});
  return {};
}

int sweep_command(const SweepOptions& o, const std::string& self) {
  SweepPlan plan;
  std::string label = o.target;
  if (o.target.size() > 5 && o.target.ends_with(".toml")) {
    plan = read_sweep_file(o.target);
    label = fs::path(o.target).stem().string();
  } else if (plan = preset_plan(o.target); !plan.members.empty()) {
  } else {
    std::string presets;
    for (const auto& p : preset_names()) presets += (presets.empty() ? "" : ", ") + p;
    try {
      find_case(o.target);
    } catch (const InputError& e) {  // it names the known cases; a sweep also takes presets
      throw InputError(std::string(e.what()) + "; sweep presets: " + presets + "; or a sweep FILE.toml");
    }
    if (o.grid.empty()) throw InputError("sweep " + o.target + ": give --grid key=v1,v2,... (or a preset: " + presets + ")");
    plan = grid_plan(o.target, o.grid);
  }
  if (!o.grid.empty() && o.target != plan.case_name) {
    // --grid on top of a preset or file: every member times every grid point.
    const SweepPlan extra = grid_plan(plan.case_name, o.grid);
    std::vector<SweepMember> members;
    for (const auto& m : plan.members)
      for (const auto& e : extra.members) {
        Settings s = m.settings;
        s.insert(s.end(), e.settings.begin(), e.settings.end());
        members.push_back({m.name + "+" + e.name, s});
      }
    plan.members = members;
  }
  plan.common.insert(plan.common.end(), o.sets.begin(), o.sets.end());
  // Check every member's parameters now: a typo fails the sweep before anything runs.
  const CaseInfo& info = find_case(plan.case_name);
  std::set<std::string> names;
  for (const auto& m : plan.members) {
    Parameters p = case_parameters(info);
    for (const auto& [k, v] : plan.common) p.set(k, v, "sweep");
    for (const auto& [k, v] : m.settings) p.set(k, v, "member " + m.name);
    if (!names.insert(m.name).second) throw InputError("two sweep members are named " + m.name);
  }
  const fs::path out = o.out_dir.empty() ? fs::path("sweeps") / label : fs::path(o.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError("cannot create sweep folder " + out.string() + ": " + ec.message());

  const auto [rank, size] = mpi_rank_and_size();
  const int threads = std::max(1, o.threads);
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1, int(std::thread::hardware_concurrency()) / threads);
  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < plan.members.size(); ++k) {
    if (int(k % std::size_t(size)) != rank) continue;
    if (member_status(out / plan.members[k].name) == "completed") {
      std::cerr << "sweep: " << plan.members[k].name << ": completed before, skipped\n";
      continue;
    }
    todo.push_back(k);
  }
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, failed = 0;
  const auto start = std::chrono::steady_clock::now();
  InterruptGuard interrupt_guard;
  bool forwarded = false;
  while ((next < todo.size() && !forwarded) || !running.empty()) {
    while (next < todo.size() && int(running.size()) < jobs && !forwarded) {
      const SweepMember& m = plan.members[todo[next]];
      fs::create_directories(out / m.name);
      running[start_member(self, plan, m, out / m.name, threads)] = todo[next++];
    }
    int wstatus = 0;
    const pid_t pid = waitpid(-1, &wstatus, WNOHANG);
    if (pid < 0) break;
    if (pid == 0) {  // none finished: pass an interrupt on to the members, once
      if (InterruptGuard::signal() != 0 && !forwarded) {
        for (const auto& [member_pid, k] : running) kill(member_pid, InterruptGuard::signal());
        forwarded = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const SweepMember& m = plan.members[it->second];
    running.erase(it);
    const std::string status = member_status(out / m.name);
    const bool ok = WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0 && status == "completed";
    if (!ok && status != "interrupted") ++failed;
    const double minutes = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 60.0;
    std::cerr << "sweep: " << m.name << ": "
              << (ok ? "completed" : status == "interrupted" ? "interrupted" : "FAILED (" + (status.empty() ? "no run.json, see run.log" : status) + ")")
              << "  [" << minutes << " min]\n";
    write_summary(plan, out);
  }
  if (forwarded) {
    write_summary(plan, out);
    std::cerr << "sweep: interrupted; the same command again resumes the unfinished members\n";
    return 128 + InterruptGuard::signal();
  }
  write_summary(plan, out);
  std::cerr << "sweep: " << out.string() << "/summary.csv (" << plan.members.size() << " members"
            << (size > 1 ? ", rank " + std::to_string(rank) + " of " + std::to_string(size) : "") << ")\n";
  if (o.plot) {
    const std::string cmd = analysis_command("plot_sweep.py") + " '" + out.string() + "'";
    if (std::system(cmd.c_str()) != 0) std::cerr << "sphfsi: warning: plotting failed (" << cmd << ")\n";
  }
  return failed > 0 ? 4 : 0;
}

}  // namespace sphfsi
