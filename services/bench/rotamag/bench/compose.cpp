#include "rotamag/bench/compose.h"

#include <algorithm>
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

ServiceSpec parseService(const Ctx& ctx, const std::string& name, const YAML::Node& key, const YAML::Node& node) {
  const std::string where = "services." + name;
  if (!validServiceName(name)) ctx.fail(key, where, "service names use letters, digits, '-', '_' and '.'");
  ctx.checkKeys(node, where, {"command", "environment", "depends_on", "ready", "job", "optional", "stop_timeout"});
  ServiceSpec s;
  s.name = name;
  s.line = key.Mark().line + 1;

  const YAML::Node cmd = node["command"];
  if (!cmd) ctx.fail(node, where, "missing 'command' (a list: [program, arg, ...])");
  if (!cmd.IsSequence() || cmd.size() == 0) ctx.fail(cmd, where + ".command", "must be a non-empty list of strings");
  for (size_t i = 0; i < cmd.size(); ++i) {
    s.command.push_back(ctx.scalar(cmd[i], where + ".command[" + std::to_string(i) + "]"));
  }
  if (s.command.front().empty()) ctx.fail(cmd, where + ".command[0]", "the program is empty");

  if (const YAML::Node env = node["environment"]) {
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

  if (const YAML::Node deps = node["depends_on"]) {
    if (!deps.IsSequence() && !deps.IsNull()) ctx.fail(deps, where + ".depends_on", "must be a list of service names");
    for (size_t i = 0; deps.IsSequence() && i < deps.size(); ++i) {
      if (!deps[i].IsScalar()) ctx.fail(deps[i], where + ".depends_on", "must be a list of service names");
      s.depends_on.push_back(deps[i].as<std::string>());
    }
  }

  if (const YAML::Node ready = node["ready"]) {
    ctx.checkKeys(ready, where + ".ready", {"topic_health", "delay", "timeout", "service"});
    if (ready["topic_health"]) s.ready.topic_health = ctx.boolean(ready["topic_health"], where + ".ready.topic_health");
    if (ready["delay"]) s.ready.delay = ctx.number(ready["delay"], where + ".ready.delay", 0);
    if (ready["timeout"]) s.ready.timeout = ctx.number(ready["timeout"], where + ".ready.timeout", 0.1);
    if (ready["service"]) s.ready.health_name = ctx.scalar(ready["service"], where + ".ready.service");
    if (!s.ready.topic_health && (ready["timeout"] || ready["service"])) {
      ctx.fail(ready, where + ".ready", "'timeout' and 'service' only apply with topic_health: true");
    }
  }
  if (node["job"]) s.job = ctx.boolean(node["job"], where + ".job");
  if (node["optional"]) s.optional = ctx.boolean(node["optional"], where + ".optional");
  if (s.job && s.optional) ctx.fail(node["optional"], where + ".optional", "a job cannot be optional");
  if (node["stop_timeout"]) s.stop_timeout = ctx.number(node["stop_timeout"], where + ".stop_timeout", 0);
  return s;
}

}  // namespace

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
