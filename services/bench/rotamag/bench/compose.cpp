#include "rotamag/bench/compose.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace rotamag::bench {

namespace {

struct Ctx {
  std::string origin;
  VariableLookup lookup;

  [[noreturn]] void fail(const YAML::Node& n, const std::string& where, const std::string& what) const {
    std::ostringstream s;
    s << origin;
    if (n.IsDefined() && n.Mark().line >= 0) s << ":" << n.Mark().line + 1;
    s << ": " << where << ": " << what;
    throw ComposeError(s.str());
  }

  void checkKeys(const YAML::Node& map, const std::string& where, const std::vector<std::string>& known) const {
    if (!map.IsMap()) fail(map, where, "must be a mapping");
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (key.rfind("x-", 0) == 0) continue;  // compose extension fields are free-form
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(kv.first, where, "unknown key '" + key + "' (known: " + list + ")");
      }
    }
  }

  std::string scalar(const YAML::Node& n, const std::string& where) const {
    if (!n.IsScalar()) fail(n, where, "must be a string");
    try {
      return expandVariables(n.as<std::string>(), lookup, where);
    } catch (const ExpandError& e) {
      std::ostringstream m;
      m << origin << ":" << n.Mark().line + 1 << ": " << e.what();
      throw ComposeError(m.str());
    }
  }

  double number(const YAML::Node& n, const std::string& where, double min) const {
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, where, "must be a number");
    }
    if (!(v >= min)) fail(n, where, "must be >= " + std::to_string(min));
    return v;
  }

  bool boolean(const YAML::Node& n, const std::string& where) const {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, where, "must be true or false");
    }
  }
};

bool validServiceName(const std::string& n) {
  if (n.empty()) return false;
  return std::all_of(n.begin(), n.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'; });
}

// YAML 1.1 merge keys (`<<: *anchor` or `<<: [*a, *b]`), which yaml-cpp reads as a plain key: the mapping's own
// keys win, then the merged mappings' in list order (shallow, as Docker Compose does).
YAML::Node resolveMerges(const Ctx& ctx, const YAML::Node& map, const std::string& where) {
  if (!map.IsDefined() || !map.IsMap()) return map;
  const YAML::Node merge = map["<<"];
  if (!merge) return map;
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& kv : map) {
    if (kv.first.as<std::string>() != "<<") out.force_insert(kv.first, kv.second);
  }
  std::vector<YAML::Node> sources;
  if (merge.IsMap()) {
    sources.push_back(merge);
  } else if (merge.IsSequence()) {
    for (const auto& m : merge) sources.push_back(m);
  }
  if (sources.empty()) ctx.fail(merge, where + ".<<", "a merge key takes a mapping or a list of mappings (*anchors)");
  for (const YAML::Node& src : sources) {
    if (!src.IsMap()) ctx.fail(merge, where + ".<<", "a merge key takes a mapping or a list of mappings (*anchors)");
    for (const auto& kv : src) {
      // Looked up through a const view: yaml-cpp's non-const operator[] would insert an empty entry.
      const YAML::Node& present = out;
      if (!present[kv.first.as<std::string>()]) out.force_insert(kv.first, kv.second);
    }
  }
  return out;
}

// depends_on: compose's list [a, b] or its long form {a: {condition: ...}}. Natively both wait for the
// dependency's x-rotamag readiness rule; service_completed_successfully (wait for an exit) has no native meaning.
std::vector<std::string> parseDependsOn(const Ctx& ctx, const YAML::Node& deps, const std::string& where) {
  std::vector<std::string> out;
  if (deps.IsNull()) return out;
  if (deps.IsSequence()) {
    for (size_t i = 0; i < deps.size(); ++i) {
      if (!deps[i].IsScalar()) ctx.fail(deps[i], where, "must be a list of service names");
      out.push_back(deps[i].as<std::string>());
    }
    return out;
  }
  if (!deps.IsMap()) ctx.fail(deps, where, "must be a list of service names (or compose's {name: {condition: ...}})");
  for (const auto& kv : deps) {
    const std::string name = kv.first.as<std::string>();
    const std::string w = where + "." + name;
    if (!kv.second.IsNull()) {
      ctx.checkKeys(kv.second, w, {"condition"});
      if (const YAML::Node c = kv.second["condition"]) {
        const std::string cond = c.IsScalar() ? c.as<std::string>() : "";
        if (cond != "service_started" && cond != "service_healthy") {
          ctx.fail(c, w + ".condition",
                   "'" + cond + "': rotamag-bench supports service_started and service_healthy (both wait for the "
                   "service's x-rotamag.ready rule)");
        }
      }
    }
    out.push_back(name);
  }
  return out;
}

void parseReady(const Ctx& ctx, const YAML::Node& ready, const std::string& where, ReadySpec& r) {
  ctx.checkKeys(ready, where, {"topic_health", "delay", "timeout", "service"});
  if (ready["topic_health"]) r.topic_health = ctx.boolean(ready["topic_health"], where + ".topic_health");
  if (ready["delay"]) r.delay = ctx.number(ready["delay"], where + ".delay", 0);
  if (ready["timeout"]) r.timeout = ctx.number(ready["timeout"], where + ".timeout", 0.1);
  if (ready["service"]) r.health_name = ctx.scalar(ready["service"], where + ".service");
  if (!r.topic_health && (ready["timeout"] || ready["service"])) {
    ctx.fail(ready, where, "'timeout' and 'service' only apply with topic_health: true");
  }
}

// Container-only compose keys: type-checked so a malformed one fails here as in `docker-compose config`, then
// ignored (natively the services run on the host, sharing its network, IPC and PID namespaces).
void checkContainerKeys(const Ctx& ctx, const YAML::Node& node, const std::string& where) {
  for (const char* key : {"image", "network_mode", "ipc", "pid"}) {
    if (const YAML::Node v = node[key]; v && !v.IsScalar()) ctx.fail(v, where + "." + key, "must be a string");
  }
  if (const YAML::Node b = node["build"]; b && !b.IsScalar()) {
    ctx.checkKeys(b, where + ".build", {"context", "dockerfile", "args", "target"});
  }
  if (const YAML::Node v = node["volumes"]) {
    if (!v.IsSequence()) ctx.fail(v, where + ".volumes", "must be a list of \"host:container[:mode]\" strings");
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].IsScalar()) ctx.fail(v[i], where + ".volumes", "must be a list of \"host:container[:mode]\" strings");
    }
  }
}

ServiceSpec parseService(const Ctx& ctx, const std::string& name, const YAML::Node& key, const YAML::Node& raw) {
  const std::string where = "services." + name;
  if (!validServiceName(name)) ctx.fail(key, where, "service names use letters, digits, '-', '_' and '.'");
  if (!raw.IsMap()) ctx.fail(raw, where, "must be a mapping");
  const YAML::Node node = resolveMerges(ctx, raw, where);
  // Compose keys (compose semantics), then the native-only shorthand kept for older files (`docker-compose
  // config` rejects it): ready, job, optional, stop_timeout, the same as in x-rotamag / stop_grace_period.
  ctx.checkKeys(node, where,
                {"command", "environment", "depends_on", "stop_grace_period", "image", "build", "network_mode", "ipc",
                 "pid", "volumes", "ready", "job", "optional", "stop_timeout"});
  ServiceSpec s;
  s.name = name;
  s.line = key.Mark().line + 1;

  const YAML::Node cmd = node["command"];
  if (!cmd) ctx.fail(raw, where, "missing 'command' (a list: [program, arg, ...])");
  if (!cmd.IsSequence() || cmd.size() == 0) ctx.fail(cmd, where + ".command", "must be a non-empty list of strings");
  for (size_t i = 0; i < cmd.size(); ++i) {
    s.command.push_back(ctx.scalar(cmd[i], where + ".command[" + std::to_string(i) + "]"));
  }
  if (s.command.front().empty()) ctx.fail(cmd, where + ".command[0]", "the program is empty");

  if (const YAML::Node env = resolveMerges(ctx, node["environment"], where + ".environment")) {
    if (env.IsMap()) {
      for (const auto& kv : env) {
        const std::string k = kv.first.as<std::string>();
        s.environment[k] = kv.second.IsNull() ? "" : ctx.scalar(kv.second, where + ".environment." + k);
      }
    } else if (env.IsSequence()) {  // compose's list form: ["KEY=value", ...]
      for (size_t i = 0; i < env.size(); ++i) {
        const std::string item = ctx.scalar(env[i], where + ".environment[" + std::to_string(i) + "]");
        const size_t eq = item.find('=');
        if (eq == std::string::npos || eq == 0) ctx.fail(env[i], where + ".environment", "'" + item + "' is not KEY=value");
        s.environment[item.substr(0, eq)] = item.substr(eq + 1);
      }
    } else if (!env.IsNull()) {
      ctx.fail(env, where + ".environment", "must be a mapping KEY: value (or a list of KEY=value)");
    }
  }

  if (const YAML::Node deps = node["depends_on"]) s.depends_on = parseDependsOn(ctx, deps, where + ".depends_on");
  checkContainerKeys(ctx, node, where);

  // The bench's settings: x-rotamag (valid compose), or the older top-level shorthand; not both for one setting.
  const YAML::Node ext = node["x-rotamag"];
  if (ext) ctx.checkKeys(ext, where + ".x-rotamag", {"ready", "job", "optional"});
  auto setting = [&](const char* k) -> std::pair<YAML::Node, std::string> {
    const YAML::Node top = node[k];
    if (!ext || !ext[k]) return {top, where + "." + k};
    if (top) ctx.fail(top, where + "." + k, "given both here and in x-rotamag; keep the x-rotamag one");
    return {ext[k], where + ".x-rotamag." + k};
  };
  if (const auto [ready, w] = setting("ready"); ready) parseReady(ctx, ready, w, s.ready);
  if (const auto [job, w] = setting("job"); job) s.job = ctx.boolean(job, w);
  if (const auto [opt, w] = setting("optional"); opt) {
    s.optional = ctx.boolean(opt, w);
    if (s.job && s.optional) ctx.fail(opt, w, "a job cannot be optional");
  }

  const YAML::Node grace = node["stop_grace_period"];
  if (grace && node["stop_timeout"]) ctx.fail(node["stop_timeout"], where + ".stop_timeout", "given with stop_grace_period; keep stop_grace_period");
  if (grace) {
    if (!grace.IsScalar()) ctx.fail(grace, where + ".stop_grace_period", "must be a compose duration such as \"15s\"");
    try {
      s.stop_timeout = parseComposeDuration(grace.as<std::string>());
    } catch (const std::invalid_argument& e) {
      ctx.fail(grace, where + ".stop_grace_period", e.what());
    }
  }
  if (node["stop_timeout"]) s.stop_timeout = ctx.number(node["stop_timeout"], where + ".stop_timeout", 0);
  return s;
}

}  // namespace

double parseComposeDuration(const std::string& text) {
  static const char* const kUnits[] = {"h", "m", "s", "ms", "us"};
  static const double kSeconds[] = {3600, 60, 1, 1e-3, 1e-6};
  const std::string why = "'" + text + "' is not a compose duration (e.g. \"15s\", \"1m30s\", \"500ms\"; units h, m, s, ms, us in that order)";
  double total = 0;
  size_t i = 0, next_unit = 0;
  if (text.empty()) throw std::invalid_argument(why);
  while (i < text.size()) {
    const size_t start = i;
    while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.')) ++i;
    if (i == start) throw std::invalid_argument(why);
    const std::string number = text.substr(start, i - start);
    if (std::count(number.begin(), number.end(), '.') > 1 || number == ".") throw std::invalid_argument(why);
    const size_t unit_start = i;
    while (i < text.size() && std::isalpha(static_cast<unsigned char>(text[i]))) ++i;
    const std::string unit = text.substr(unit_start, i - unit_start);
    size_t u = next_unit;
    while (u < 5 && unit != kUnits[u]) ++u;
    if (u == 5) throw std::invalid_argument(why);
    total += std::stod(number) * kSeconds[u];
    next_unit = u + 1;
  }
  return total;
}

const ServiceSpec* ComposeFile::find(const std::string& name) const {
  for (const auto& s : services) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

namespace {

ComposeFile parseComposeText(const std::string& yaml_text, const std::map<std::string, std::string>& variables,
                             const std::string& origin) {
  Ctx ctx;
  ctx.origin = origin;
  ctx.lookup = [&variables](const std::string& name) -> std::optional<std::string> {
    if (auto it = variables.find(name); it != variables.end()) return it->second;
    if (const char* v = std::getenv(name.c_str())) return std::string(v);
    return std::nullopt;
  };

  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ComposeError(origin + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw ComposeError(origin + ": the file must be a mapping with a 'services' key");
  ctx.checkKeys(root, "top level", {"services", "name", "version"});
  const YAML::Node services = root["services"];
  if (!services || !services.IsMap() || services.size() == 0) {
    ctx.fail(root, "top level", "'services' must be a non-empty mapping of service name -> definition");
  }

  ComposeFile compose;
  compose.origin = origin;
  for (const auto& kv : services) {
    const std::string name = kv.first.as<std::string>();
    compose.services.push_back(parseService(ctx, name, kv.first, kv.second));
  }
  for (const auto& s : compose.services) {
    for (const auto& d : s.depends_on) {
      if (d == s.name) throw ComposeError(origin + ":" + std::to_string(s.line) + ": services." + s.name + ".depends_on: a service cannot depend on itself");
      if (!compose.find(d)) {
        throw ComposeError(origin + ":" + std::to_string(s.line) + ": services." + s.name + ".depends_on: unknown service '" + d + "'");
      }
    }
  }
  startOrder(compose);  // throws on a cycle
  return compose;
}

}  // namespace

ComposeFile parseCompose(const std::string& yaml_text, const std::map<std::string, std::string>& variables,
                         const std::string& origin) {
  // A key or value of the wrong shape (a complex "? key", a list for a name) let yaml-cpp's own error out (found
  // by tests/fuzz compose): origin:line: what.
  try {
    return parseComposeText(yaml_text, variables, origin);
  } catch (const YAML::Exception& e) {
    throw ComposeError(origin + (e.mark.is_null() ? "" : ":" + std::to_string(e.mark.line + 1)) + ": " + e.msg);
  }
}

ComposeFile loadCompose(const std::string& path, const std::map<std::string, std::string>& variables) {
  std::ifstream in(path);
  if (!in) throw ComposeError(path + ": cannot open the compose file");
  std::stringstream buf;
  buf << in.rdbuf();
  return parseCompose(buf.str(), variables, path);
}

std::vector<std::string> startOrder(const ComposeFile& compose) {
  enum class Mark { kNone, kVisiting, kDone };
  std::map<std::string, Mark> mark;
  std::vector<std::string> order, stack;
  std::function<void(const ServiceSpec&)> visit = [&](const ServiceSpec& s) {
    Mark& m = mark[s.name];
    if (m == Mark::kDone) return;
    if (m == Mark::kVisiting) {
      std::string cycle;
      auto it = std::find(stack.begin(), stack.end(), s.name);
      for (; it != stack.end(); ++it) cycle += *it + " -> ";
      throw ComposeError(compose.origin + ": dependency cycle in depends_on: " + cycle + s.name);
    }
    m = Mark::kVisiting;
    stack.push_back(s.name);
    for (const auto& d : s.depends_on) {
      const ServiceSpec* dep = compose.find(d);
      if (!dep) throw ComposeError(compose.origin + ": services." + s.name + ".depends_on: unknown service '" + d + "'");
      visit(*dep);
    }
    stack.pop_back();
    mark[s.name] = Mark::kDone;
    order.push_back(s.name);
  };
  for (const auto& s : compose.services) visit(s);
  return order;
}

}  // namespace rotamag::bench
