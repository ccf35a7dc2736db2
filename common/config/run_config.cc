#include "config/run_config.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

#include "config/count_ranges.h"
#include "config/parse_error.h"
#include "modelspec/model_proto.h"
#include "util/input_error.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::TextFormat;

// Keeps protobuf's first syntax error (0-based line and column, as reported).
class FirstErrorCollector : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (seen_) return;
    seen_ = true;
    line_ = line;
    column_ = column;
    message_ = message;
  }
  bool seen() const { return seen_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& message() const { return message_; }

 private:
  bool seen_ = false;
  int line_ = 0, column_ = 0;
  std::string message_;
};

// Finds where a field was written, by its dotted path ("sim.max_steps").
class Locator {
 public:
  Locator(const TextFormat::ParseInfoTree& tree, std::string file)
      : tree_(tree), file_(std::move(file)) {}

  // 1-based line of the deepest part of `path` that was written; 0 if none.
  int line(const std::string& path) const {
    const Descriptor* d = proto::RunConfig::descriptor();
    const TextFormat::ParseInfoTree* tree = &tree_;
    int best = 0;
    std::istringstream parts(path);
    std::string part;
    while (std::getline(parts, part, '.')) {
      const FieldDescriptor* f = d ? d->FindFieldByName(part) : nullptr;
      if (!f || !tree) break;
      const int index = f->is_repeated() ? 0 : -1;
      const auto loc = tree->GetLocation(f, index);
      if (loc.line < 0) break;
      best = loc.line + 1;
      if (f->type() != FieldDescriptor::TYPE_MESSAGE) break;
      tree = tree->GetTreeForNested(f, index);
      d = f->message_type();
    }
    return best;
  }

  [[noreturn]] void fail(const std::string& path, const std::string& reason) const {
    throw InputError(file_, line(path), path + ": " + reason);
  }

  const std::string& file() const { return file_; }

 private:
  const TextFormat::ParseInfoTree& tree_;
  std::string file_;
};

std::string resolve_path(const std::string& config_path, const std::string& p) {
  namespace fs = std::filesystem;
  if (p.empty() || fs::path(p).is_absolute() || config_path.empty()) return p;
  return (fs::path(config_path).parent_path() / p).lexically_normal().string();
}

void require_file(const Locator& loc, const std::string& field, const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    loc.fail(field, "no such file '" + path + "'");
  }
}

std::string fmt_number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// A whole-number field, checked against its range in config/count_ranges.h.
int checked_uint(const Locator& loc, const std::string& field, uint64_t value) {
  const std::optional<CountRange> range = count_range(field);
  if (!range) throw std::logic_error("no range for " + field + " in config/count_ranges.cc");
  if (!range->contains(value))
    loc.fail(field, range->describe() + ", got " + std::to_string(value));
  return static_cast<int>(value);
}

WarehouseSpec warehouse_spec(const proto::WarehouseGenerator& g, const Locator& loc) {
  const std::string p = "map.warehouse.";
  WarehouseSpec s;
  if (g.width() == 0) loc.fail(p + "width", "required (8..4096)");
  if (g.height() == 0) loc.fail(p + "height", "required (8..4096)");
  s.width = checked_uint(loc, p + "width", g.width());
  s.height = checked_uint(loc, p + "height", g.height());
  if (g.has_aisle_width()) s.aisle_width = checked_uint(loc, p + "aisle_width", g.aisle_width());
  s.cross_aisle_width = s.aisle_width;
  s.border_width = s.aisle_width;
  if (g.has_cross_aisle_width()) {
    s.cross_aisle_width = checked_uint(loc, p + "cross_aisle_width", g.cross_aisle_width());
  }
  if (g.has_shelf_depth()) s.shelf_depth = checked_uint(loc, p + "shelf_depth", g.shelf_depth());
  if (g.has_shelf_length()) {
    s.shelf_length = checked_uint(loc, p + "shelf_length", g.shelf_length());
  }
  if (g.has_border_width()) {
    s.border_width = checked_uint(loc, p + "border_width", g.border_width());
  }
  if (g.has_station_spacing()) {
    s.station_spacing = checked_uint(loc, p + "station_spacing", g.station_spacing());
  }
  if (g.has_shelf_gap_prob()) {
    if (!(g.shelf_gap_prob() >= 0.0 && g.shelf_gap_prob() < 1.0)) {
      loc.fail(p + "shelf_gap_prob",
               "must be in [0, 1), got " + std::to_string(g.shelf_gap_prob()));
    }
    s.shelf_gap_prob = g.shelf_gap_prob();
  }
  if (g.has_pillars()) s.pillars = checked_uint(loc, p + "pillars", g.pillars());
  if (g.has_seed()) s.seed = g.seed();
  return s;
}

float checked_weight(const Locator& loc, const std::string& field, double v) {
  if (!std::isfinite(v) || std::abs(v) > 1e6) {
    loc.fail(field, "must be a finite number of magnitude at most 1e6, got " + std::to_string(v));
  }
  return static_cast<float>(v);
}

double checked_seconds(const Locator& loc, const std::string& field, double v, double lo,
                       double hi) {
  if (!(v >= lo && v <= hi)) {
    loc.fail(field, "must be in [" + fmt_number(lo) + ", " + fmt_number(hi) + "] seconds, got " +
                        std::to_string(v));
  }
  return v;
}

// transport.security, when enabled: this process's six files, from dir and
// identity (GRAPHPROX_SECURITY_IDENTITY overrides the identity, and with it
// identity_certificate and private_key) and the explicit fields.
transport::SecuritySettings load_security(const proto::SecurityConfig& c,
                                          const std::string& config_path, const Locator& loc) {
  const std::string p = "transport.security.";
  const std::string env_identity = transport::identity_from_env();
  const std::string identity = env_identity.empty() ? c.identity() : env_identity;
  const std::string origin =
      env_identity.empty() ? "" : " (identity from GRAPHPROX_SECURITY_IDENTITY)";
  if (!identity.empty() && !transport::valid_identity_name(identity)) {
    loc.fail(p + "identity", "use 1 to 64 of A-Z a-z 0-9 . _ - (not starting with .), got '" +
                                 identity + "'" + origin);
  }
  const std::string dir = resolve_path(config_path, c.dir());
  if (!c.dir().empty()) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
      loc.fail(p + "dir", "no such folder '" + dir + "'");
  }
  transport::SecuritySettings out = transport::security_from_dir(dir, identity);
  struct File {
    const char* field;
    bool given;
    const std::string& value;
    std::string& path;
    bool per_identity;  // identities/<identity>/...
  };
  const File files[] = {
      {"identity_ca", c.has_identity_ca(), c.identity_ca(), out.identity_ca, false},
      {"identity_certificate", c.has_identity_certificate(), c.identity_certificate(),
       out.identity_certificate, true},
      {"private_key", c.has_private_key(), c.private_key(), out.private_key, true},
      {"permissions_ca", c.has_permissions_ca(), c.permissions_ca(), out.permissions_ca, false},
      {"governance", c.has_governance(), c.governance(), out.governance, false},
      {"permissions", c.has_permissions(), c.permissions(), out.permissions, false},
  };
  for (const File& f : files) {
    const std::string field = p + f.field;
    const bool explicit_file = f.given && !(f.per_identity && !env_identity.empty());
    if (explicit_file) {
      if (f.value.empty()) loc.fail(field, "empty path");
      f.path = resolve_path(config_path, f.value);
      require_file(loc, field, f.path);
      continue;
    }
    if (c.dir().empty()) {
      loc.fail(field, "required when security is enabled (or give transport.security.dir)");
    }
    if (f.per_identity && identity.empty()) {
      loc.fail(p + "identity", "required with dir: this process's identity in " + dir +
                                   "/identities (or set GRAPHPROX_SECURITY_IDENTITY)");
    }
    std::error_code ec;
    if (!std::filesystem::is_regular_file(f.path, ec)) {
      loc.fail(field, "no such file '" + f.path + "' (from transport.security.dir" +
                          (f.per_identity ? " and identity '" + identity + "'" + origin : "") +
                          "; deploy/security/make_security.sh makes it)");
    }
  }
  return out;
}

void load_transport(RunSetup& s, const Locator& loc) {
  const proto::TransportConfig& t = s.config.transport();
  transport::TransportSettings& out = s.transport;
  const std::string p = "transport.";
  if (t.has_domain_id()) {
    out.domain_id = checked_uint(loc, p + "domain_id", t.domain_id());
  }
  if (t.has_max_blocking_time_s()) {
    out.max_blocking_time_s =
        checked_seconds(loc, p + "max_blocking_time_s", t.max_blocking_time_s(), 0.001, 3600.0);
  }
  if (t.has_heartbeat_period_s()) {
    out.heartbeat_period_s =
        checked_seconds(loc, p + "heartbeat_period_s", t.heartbeat_period_s(), 0.01, 3600.0);
  }
  if (t.has_trajectory_queue()) {
    out.trajectory_queue = checked_uint(loc, p + "trajectory_queue", t.trajectory_queue());
  }
  if (t.has_heartbeat_queue()) {
    out.heartbeat_queue = checked_uint(loc, p + "heartbeat_queue", t.heartbeat_queue());
  }
  if (t.has_max_chunk_bytes())
    out.max_chunk_bytes = checked_uint(loc, p + "max_chunk_bytes", t.max_chunk_bytes());
  if (t.has_max_weights_bytes())
    out.max_weights_bytes = checked_uint(loc, p + "max_weights_bytes", t.max_weights_bytes());
  if (t.has_max_message_bytes())
    out.max_message_bytes = checked_uint(loc, p + "max_message_bytes", t.max_message_bytes());
  if (t.security().enabled()) out.security = load_security(t.security(), s.config_path, loc);
}

void load_map(RunSetup& s, const Locator& loc) {
  const proto::MapSource& m = s.config.map();
  switch (m.source_case()) {
    case proto::MapSource::kFile: {
      const std::string path = resolve_path(s.config_path, m.file());
      if (m.file().empty()) loc.fail("map.file", "empty path");
      require_file(loc, "map.file", path);
      s.map = std::make_shared<const GridMap>(read_movingai_map(path));
      s.map_source = path;
      break;
    }
    case proto::MapSource::kWarehouse: {
      const WarehouseSpec spec = warehouse_spec(m.warehouse(), loc);
      try {
        s.map = std::make_shared<const GridMap>(generate_warehouse(spec));
      } catch (const std::invalid_argument& e) {
        loc.fail("map.warehouse", e.what());
      }
      s.map_source = spec.describe();
      break;
    }
    case proto::MapSource::SOURCE_NOT_SET:
      loc.fail("map", s.config.has_map()
                          ? "give either 'file' or 'warehouse { ... }'"
                          : "required: map { file: \"x.map\" } or map { warehouse { ... } }");
  }
}

void load_tasks(RunSetup& s, const Locator& loc) {
  const proto::TaskSource& t = s.config.tasks();
  if (t.source_case() != proto::TaskSource::kScenario) return;
  const std::string path = resolve_path(s.config_path, t.scenario().file());
  if (t.scenario().file().empty()) loc.fail("tasks.scenario.file", "required");
  require_file(loc, "tasks.scenario.file", path);
  Scenario scen = read_movingai_scen(path);
  validate_scenario(scen, *s.map);
  s.scenario = std::move(scen);
}

// A number as written in a config ("2", "0.0003"), not std::to_string's "2.000000".
std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// Checks lo <= v <= hi (or lo < v when open_lo, v < hi when open_hi).
double checked_real(const Locator& loc, const std::string& field, double v, double lo, double hi,
                    bool open_lo, bool open_hi) {
  const bool ok = std::isfinite(v) && (open_lo ? v > lo : v >= lo) && (open_hi ? v < hi : v <= hi);
  if (!ok) {
    loc.fail(field, "must be in " + std::string(open_lo ? "(" : "[") + number(lo) + ", " +
                        number(hi) + (open_hi ? ")" : "]") + ", got " + number(v));
  }
  return v;
}

void load_ppo(RunSetup& s, const Locator& loc) {
  const proto::PpoConfig& p = s.config.ppo();
  PpoConfig& o = s.ppo;
  const std::string f = "ppo.";
  if (p.has_learning_rate())
    o.learning_rate = checked_real(loc, f + "learning_rate", p.learning_rate(), 0, 1, true, false);
  if (p.has_lr_schedule()) {
    if (p.lr_schedule() == "constant") {
      o.lr_schedule = LrSchedule::kConstant;
    } else if (p.lr_schedule() == "linear") {
      o.lr_schedule = LrSchedule::kLinear;
    } else {
      loc.fail(f + "lr_schedule",
               "must be \"constant\" or \"linear\", got \"" + p.lr_schedule() + "\"");
    }
  }
  if (p.has_env_step_budget()) o.env_step_budget = p.env_step_budget();
  if (o.lr_schedule == LrSchedule::kLinear && o.env_step_budget == 0) {
    loc.fail(f + "lr_schedule", "\"linear\" needs ppo.env_step_budget > 0");
  }
  if (p.has_gamma()) o.gamma = checked_real(loc, f + "gamma", p.gamma(), 0, 1, false, false);
  if (p.has_gae_lambda())
    o.gae_lambda = checked_real(loc, f + "gae_lambda", p.gae_lambda(), 0, 1, false, false);
  if (p.has_clip()) o.clip = checked_real(loc, f + "clip", p.clip(), 0, 1, true, true);
  if (p.has_value_clip())
    o.value_clip = checked_real(loc, f + "value_clip", p.value_clip(), 0, 1e6, false, false);
  if (p.has_value_coef())
    o.value_coef = checked_real(loc, f + "value_coef", p.value_coef(), 0, 1e3, false, false);
  if (p.has_entropy_coef())
    o.entropy_coef = checked_real(loc, f + "entropy_coef", p.entropy_coef(), 0, 1, false, false);
  if (p.has_epochs()) o.epochs = checked_uint(loc, f + "epochs", p.epochs());
  if (p.has_minibatches()) o.minibatches = checked_uint(loc, f + "minibatches", p.minibatches());
  if (p.has_max_grad_norm()) {
    o.max_grad_norm =
        checked_real(loc, f + "max_grad_norm", p.max_grad_norm(), 0, 1e6, false, false);
  }
  if (p.has_value_norm()) o.value_norm = p.value_norm();
  if (p.has_adam_eps())
    o.adam_eps = checked_real(loc, f + "adam_eps", p.adam_eps(), 0, 1, true, true);
  if (p.has_batch_chunks())
    o.batch_chunks = checked_uint(loc, f + "batch_chunks", p.batch_chunks());
  if (p.has_max_policy_lag())
    o.max_policy_lag = checked_uint(loc, f + "max_policy_lag", p.max_policy_lag());
}

void load_actor(RunSetup& s, const Locator& loc) {
  const proto::ActorConfig& a = s.config.actor();
  if (a.has_envs()) s.actor.envs = checked_uint(loc, "actor.envs", a.envs());
  if (a.has_chunk_steps())
    s.actor.chunk_steps = checked_uint(loc, "actor.chunk_steps", a.chunk_steps());
  if (a.has_collects_per_version()) {
    s.actor.collects_per_version =
        checked_uint(loc, "actor.collects_per_version", a.collects_per_version());
  }
}

// Every whole number under `m` that has a range, checked against it (for
// the model section, whose reader says only "must be >= 1").
void check_counts(const google::protobuf::Message& m, const std::string& prefix,
                  const Locator& loc) {
  const google::protobuf::Reflection* r = m.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  r->ListFields(m, &fields);
  for (const FieldDescriptor* f : fields) {
    const std::string path = prefix + f->name();
    if (f->is_repeated() || !count_range(path)) {
      if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && !f->is_repeated())
        check_counts(r->GetMessage(m, f), path + ".", loc);
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_UINT32) {
      checked_uint(loc, path, r->GetUInt32(m, f));
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_UINT64) {
      checked_uint(loc, path, r->GetUInt64(m, f));
    }
  }
}

void load_model(RunSetup& s, const Locator& loc) {
  check_counts(s.config.model(), "model.", loc);
  try {
    s.model = model_spec_from_proto(s.config.model(), MissingFields::kUseDefaults);
  } catch (const ModelSpecError& e) {
    loc.fail("model." + e.field(), e.reason());
  }
}

}  // namespace

std::unique_ptr<TaskSource> RunSetup::make_tasks(uint64_t task_seed) const {
  if (scenario) return std::make_unique<ScenarioTaskSource>(map, *scenario, robots, task_seed);
  return std::make_unique<RandomTaskSource>(map, robots, task_seed);
}

int max_robots(const RunSetup& setup) {
  if (setup.scenario) return static_cast<int>(setup.scenario->entries.size());
  if (setup.map->largest_component() < 0) return 0;
  const int free =
      static_cast<int>(setup.map->component_nodes(setup.map->largest_component()).size());
  return free >= 2 ? free : 0;  // a lone robot still needs a goal apart from its start
}

void set_robots(RunSetup& setup, int robots, const std::string& origin, int line) {
  const std::string file = origin;
  if (robots < 1)
    throw InputError(file, line, "robots: must be at least 1, got " + std::to_string(robots));
  const int most = max_robots(setup);
  if (robots > most) {
    const std::string what =
        setup.scenario
            ? "the scenario " + setup.scenario->path + " has " + std::to_string(most) + " rows"
            : "the largest connected component of " + setup.map_source + " has " +
                  std::to_string(most) + " usable free cells";
    throw InputError(file, line, "robots: " + std::to_string(robots) + " robots, but " + what);
  }
  setup.robots = robots;
}

RunSetup parse_run_config(const std::string& text, const std::string& path) {
  RunSetup s;
  s.config_path = path;
  TextFormat::Parser parser;
  FirstErrorCollector errors;
  TextFormat::ParseInfoTree tree;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&tree);
  if (!parser.ParseFromString(text, &s.config)) {
    if (!errors.seen()) throw InputError(path, 0, "cannot parse");
    const ConfigParseError e = explain_parse_error(
        text, *proto::RunConfig::descriptor(), errors.line(), errors.column(), errors.message());
    throw InputError(path, e.line, e.column, e.reason);
  }
  const Locator loc(tree, path);
  const proto::RunConfig& c = s.config;

  if (!c.run_id().empty()) {
    static const std::regex kId("[A-Za-z0-9_-]{1,64}");
    if (!std::regex_match(c.run_id(), kId)) {
      loc.fail("run_id", "use 1 to 64 of A-Z a-z 0-9 _ -, got '" + c.run_id() + "'");
    }
    s.run_id = c.run_id();
  }
  if (c.has_seed()) s.seed = c.seed();
  load_map(s, loc);
  load_tasks(s, loc);

  if (c.has_sim()) {
    const proto::SimulatorConfig& sim = c.sim();
    if (sim.has_max_steps()) s.sim.max_steps = checked_uint(loc, "sim.max_steps", sim.max_steps());
    if (sim.has_lifelong_goals()) s.sim.lifelong_goals = sim.lifelong_goals();
    const proto::RewardWeights& r = sim.reward();
    if (r.has_step()) s.sim.reward.step = checked_weight(loc, "sim.reward.step", r.step());
    if (r.has_goal()) s.sim.reward.goal = checked_weight(loc, "sim.reward.goal", r.goal());
    if (r.has_collision()) {
      s.sim.reward.collision = checked_weight(loc, "sim.reward.collision", r.collision());
    }
    if (r.has_progress()) {
      s.sim.reward.progress = checked_weight(loc, "sim.reward.progress", r.progress());
    }
    if (r.has_progress_around_parked())
      s.sim.reward.progress_around_parked = r.progress_around_parked();
  }
  if (c.has_planners()) {
    const proto::PlannerConfig& p = c.planners();
    if (p.has_time_limit_s()) {
      if (!(p.time_limit_s() > 0.0 && p.time_limit_s() <= 86400.0)) {
        loc.fail("planners.time_limit_s",
                 "must be in (0, 86400], got " + std::to_string(p.time_limit_s()));
      }
      s.planner_limits.time_limit_s = p.time_limit_s();
    }
    if (p.has_max_nodes()) {
      s.planner_limits.max_nodes = checked_uint(loc, "planners.max_nodes", p.max_nodes());
    }
    if (p.has_greedy_epsilon()) {
      if (!(p.greedy_epsilon() >= 0.0 && p.greedy_epsilon() <= 1.0)) {
        loc.fail("planners.greedy_epsilon",
                 "must be in [0, 1], got " + std::to_string(p.greedy_epsilon()));
      }
      s.greedy_epsilon = p.greedy_epsilon();
    }
  }
  s.planner_limits.max_steps = s.sim.max_steps;
  if (c.has_eval()) {
    if (c.eval().has_episodes()) {
      s.eval_episodes = checked_uint(loc, "eval.episodes", c.eval().episodes());
    }
    if (c.eval().has_seed()) s.eval_seed = c.eval().seed();
  }
  if (c.has_transport()) load_transport(s, loc);
  load_ppo(s, loc);
  load_actor(s, loc);
  load_model(s, loc);
  if (loc.line("robots") == 0 && c.robots() == 0) {
    throw InputError(path, 0, "robots: required (the number of robots, at least 1)");
  }
  set_robots(s, static_cast<int>(std::min<uint32_t>(c.robots(), 1u << 30)), path,
             loc.line("robots"));
  return s;
}

RunSetup load_run_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open config file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_run_config(text.str(), path);
}

RunSetup setup_from_files(const std::string& map_path, const std::string& scen_path, int robots) {
  RunSetup s;
  std::string map_file = map_path;
  if (!scen_path.empty()) {
    Scenario scen = read_movingai_scen(scen_path);
    if (map_file.empty()) map_file = scenario_map_path(scen);
    s.scenario = std::move(scen);
  }
  if (map_file.empty())
    throw InputError("--map", 0, "give --map (and optionally --scen) or --config");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(map_file, ec)) {
    throw InputError(map_file, 0,
                     map_path.empty() ? "no such file (the map named by " + scen_path + ")"
                                      : "no such file (--map)");
  }
  s.map = std::make_shared<const GridMap>(read_movingai_map(map_file));
  s.map_source = map_file;
  if (s.scenario) validate_scenario(*s.scenario, *s.map);
  set_robots(s, robots, "--agents", 0);
  return s;
}

}  // namespace gp
