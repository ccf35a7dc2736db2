#include "learner/run_dir.h"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "util/atomic_file.h"
#include "util/clock.h"
#include "util/input_error.h"
#include "util/json_reader.h"
#include "util/json_writer.h"
#include "util/machine.h"
#include "util/proto_json.h"

namespace gp {

namespace fs = std::filesystem;

std::string describe_init_policy(const std::string& path, uint64_t version) {
  double env_steps = 0.0, wall_s = 0.0;
  const fs::path summary = fs::path(path).parent_path() / "summary.json";
  if (fs::exists(summary)) {
    const Json s = read_json_file(summary.string());
    try {
      env_steps = s["env_steps"].number;
      wall_s = s["wall_s"].number;
    } catch (const JsonError& e) {
      throw InputError(summary.string(), 0, e.what());
    }
  }
  JsonWriter w;
  w.begin_object();
  w.key("path").value(path);
  w.key("version").value(static_cast<unsigned long long>(version));
  w.key("env_steps").value(env_steps);
  w.key("wall_s").value(wall_s);
  w.end_object();
  return w.str() + "\n";
}

RunDir::RunDir(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw InputError(dir_, 0, "cannot create the run dir: " + ec.message());
}

std::string RunDir::file(const std::string& name) const { return (fs::path(dir_) / name).string(); }

void RunDir::keep_config_copy(const std::string& config_path) const {
  const std::string copy = file("config.textproto");
  const std::string text = read_file(config_path);
  if (fs::exists(copy)) {
    const std::string before = read_file(copy);
    if (before == text) return;
    write_file_atomically(copy + ".previous", before);
  }
  write_file_atomically(copy, text);
}

void RunDir::write_dds_file(const std::string& run_id, uint32_t domain_id,
                            const std::string& partition,
                            const graphprox::proto::LearnerIdentity& learner) const {
  JsonWriter w;
  w.begin_object();
  w.key("run_id").value(run_id);
  w.key("domain_id").value(static_cast<unsigned long long>(domain_id));
  w.key("partition").value(partition);
  w.key("learner_host").value(learner.host());
  w.key("learner_pid").value(static_cast<unsigned long long>(learner.pid()));
  w.end_object();
  write_file_atomically(file("dds.json"), w.str() + "\n");
}

void RunDir::write_init_policy(const std::string& json) const {
  write_file_atomically(file("init_policy.json"), json);
}

void RunDir::open_metrics() {
  metrics_.open(file("metrics.jsonl"), std::ios::app);
  if (!metrics_) throw InputError(dir_, 0, "cannot write metrics.jsonl in the run dir");
}

void RunDir::append_metrics(const graphprox::proto::Status& status) {
  metrics_ << proto_to_json_line(status) << "\n";
  metrics_.flush();
}

void RunDir::write_summary(const graphprox::proto::Status& s, const RunSummary& summary) const {
  JsonWriter w;
  w.begin_object();
  w.key("run_id").value(s.run_id());
  w.key("config").value(summary.config_path);
  w.key("model").value(summary.model);
  w.key("end").value(summary.end);
  w.key("policy_version").value(static_cast<unsigned long long>(s.policy_version()));
  w.key("updates").value(static_cast<unsigned long long>(s.updates()));
  w.key("env_steps").value(static_cast<unsigned long long>(s.env_steps()));
  // With training floors the robot count varies per episode: no product.
  if (summary.robots > 0) {
    w.key("robot_transitions")
        .value(
            static_cast<unsigned long long>(s.env_steps() * static_cast<uint64_t>(summary.robots)));
  }
  w.key("wall_s").value(s.wall_s());
  w.key("episodes").value(static_cast<unsigned long long>(s.episodes()));
  w.key("rolling_success_rate").value(s.success_rate());
  w.key("rolling_all_success_rate").value(s.all_success_rate());
  w.key("chunks_trained").value(static_cast<unsigned long long>(s.chunks_trained()));
  w.key("chunks_received").value(static_cast<unsigned long long>(s.chunks_received()));
  w.key("chunks_received_by_actor").begin_object();
  for (const auto& [actor, n] : summary.chunks_received_by_actor)
    w.key(std::to_string(actor)).value(static_cast<unsigned long long>(n));
  w.end_object();
  const std::string init_policy = file("init_policy.json");
  if (fs::exists(init_policy)) {
    try {
      const Json p = read_json_file(init_policy);
      const std::string path = p["path"].string;
      const double version = p["version"].number, steps = p["env_steps"].number,
                   wall = p["wall_s"].number;
      w.key("init_policy").begin_object();
      w.key("path").value(path);
      w.key("version").value(version);
      w.key("env_steps").value(steps);
      w.key("wall_s").value(wall);
      w.end_object();
    } catch (const std::runtime_error& e) {  // InputError or JsonError
      spdlog::error("summary.json: leaving out init_policy: {}", e.what());
    }
  }
  w.key("finished_utc").value(utc_timestamp());
  w.key("machine").value(machine_description());
  w.end_object();
  write_file_atomically(file("summary.json"), w.str() + "\n");
}

}  // namespace gp
