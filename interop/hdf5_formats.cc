// Minari (a dataset directory around data/main_data.hdf5, one group per
// episode) and robomimic (data/demo_N with obs/<key> groups).
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>

#include "formats.h"

namespace lfd_interop {

std::vector<std::string> choose_keys(const std::vector<std::string>& available,
                                     const std::vector<std::string>& wanted,
                                     const std::string& where, const std::string& group) {
  if (wanted.empty()) return available;  // sorted by the reader
  for (const std::string& k : wanted)
    if (std::find(available.begin(), available.end(), k) == available.end()) {
      std::string all;
      for (const auto& a : available) all += (all.empty() ? "" : ", ") + a;
      fail(LFD_E_FORMAT, "%s: the observation key '%s' is not in '%s' (it has: %s)",
           where.c_str(), k.c_str(), group.c_str(), all.c_str());
    }
  return wanted;
}

namespace {

bool is_dir(const std::string& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// Python's json writes Infinity, -Infinity and NaN: read them as text
// tokens nlohmann accepts ("inf" strings), leaving quoted strings alone.
nlohmann::json parse_python_json(const std::string& text, const std::string& where,
                                 const char* what) {
  std::string out;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < text.size()) out += text[++i];
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    if (text.compare(i, 9, "-Infinity") == 0) { out += "\"-inf\""; i += 8; continue; }
    if (text.compare(i, 8, "Infinity") == 0) { out += "\"inf\""; i += 7; continue; }
    if (text.compare(i, 3, "NaN") == 0) { out += "\"nan\""; i += 2; continue; }
    out += c;
  }
  nlohmann::json j = nlohmann::json::parse(out, nullptr, false);
  if (j.is_discarded())
    fail(LFD_E_FORMAT, "%s: %s is not valid JSON", where.c_str(), what);
  return j;
}

float json_float(const nlohmann::json& v) {
  if (v.is_number()) return static_cast<float>(v.get<double>());
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s == "inf") return INFINITY;
    if (s == "-inf") return -INFINITY;
  }
  return NAN;
}

// Box bounds of a serialized Gymnasium space (Minari's form), or false.
bool box_bounds(const nlohmann::json& space, size_t n, std::vector<float>* low,
                std::vector<float>* high) {
  if (!space.is_object() || space.value("type", "") != "Box") return false;
  if (!space.contains("low") || !space.contains("high")) return false;
  auto flat = [](const nlohmann::json& a, std::vector<float>* out) {
    std::vector<const nlohmann::json*> stack{&a};
    while (!stack.empty()) {
      const nlohmann::json* x = stack.back();
      stack.pop_back();
      if (x->is_array()) {
        for (auto it = x->rbegin(); it != x->rend(); ++it) stack.push_back(&*it);
      } else {
        out->push_back(json_float(*x));
      }
    }
  };
  std::vector<float> lo, hi;
  flat(space["low"], &lo);
  flat(space["high"], &hi);
  if (lo.size() == 1 && n > 1) lo.assign(n, lo[0]);
  if (hi.size() == 1 && n > 1) hi.assign(n, hi[0]);
  if (lo.size() != n || hi.size() != n) return false;
  for (size_t i = 0; i < n; ++i)
    if (std::isnan(lo[i]) || std::isnan(hi[i]) || lo[i] > hi[i]) return false;
  *low = lo;
  *high = hi;
  return true;
}

std::string python_json_floats(const std::vector<float>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    s += std::isinf(v[i]) ? (v[i] > 0 ? "Infinity" : "-Infinity") : float_text(v[i]);
  }
  return s + "]";
}

std::string box_json(const std::vector<float>& low, const std::vector<float>& high) {
  return "{\"type\": \"Box\", \"dtype\": \"float32\", \"shape\": [" +
         std::to_string(low.size()) + "], \"low\": " + python_json_floats(low) +
         ", \"high\": " + python_json_floats(high) + "}";
}

// Rows of `key` (observations of an episode): a dataset, or a group of keys
// joined row by row. Fields name each key's columns.
Array read_joined(const H5Reader& r, const std::string& key, const std::vector<std::string>& want,
                  std::vector<Field>* fields) {
  if (!r.is_group(key)) return r.read(key);
  const std::vector<std::string> keys = choose_keys(r.children(key), want, r.path(), key);
  if (keys.empty()) fail(LFD_E_FORMAT, "%s: the group '%s' is empty", r.path().c_str(), key.c_str());
  std::vector<Array> parts;
  for (const std::string& k : keys) {
    parts.push_back(r.read(key + "/" + k));
    if (parts.back().shape.empty())
      fail(LFD_E_FORMAT, "%s: '%s/%s' is a scalar", r.path().c_str(), key.c_str(), k.c_str());
    if (parts.back().rows() != parts[0].rows())
      fail(LFD_E_FORMAT, "%s: '%s/%s' has %zu rows, '%s/%s' has %zu (ragged keys)",
           r.path().c_str(), key.c_str(), k.c_str(), parts.back().rows(), key.c_str(),
           keys[0].c_str(), parts[0].rows());
  }
  Array out;
  const size_t rows = parts[0].rows();
  size_t width = 0;
  fields->clear();
  for (size_t i = 0; i < parts.size(); ++i) {
    fields->push_back(Field{keys[i], static_cast<uint32_t>(width),
                            static_cast<uint32_t>(parts[i].row_size())});
    width += parts[i].row_size();
  }
  out.shape = {rows, width};
  out.values.reserve(rows * width);
  for (size_t t = 0; t < rows; ++t)
    for (const Array& p : parts)
      out.values.insert(out.values.end(), p.values.begin() + t * p.row_size(),
                        p.values.begin() + (t + 1) * p.row_size());
  return out;
}

void check_rows(const Array& a, size_t rows, size_t width, const std::string& where,
                const std::string& key) {
  if (a.shape.empty() || a.rows() != rows || a.row_size() != width)
    fail(LFD_E_FORMAT, "%s: '%s' has shape %zu x %zu; expected %zu x %zu", where.c_str(),
         key.c_str(), a.shape.empty() ? size_t{0} : a.rows(), a.row_size(), rows, width);
}

size_t episode_number(const std::string& name, const char* prefix) {
  const size_t n = std::strlen(prefix);
  if (name.compare(0, n, prefix) != 0 || name.size() == n) return SIZE_MAX;
  for (size_t i = n; i < name.size(); ++i)
    if (name[i] < '0' || name[i] > '9') return SIZE_MAX;
  return std::stoull(name.substr(n));
}

std::vector<std::string> numbered(const std::vector<std::string>& names, const char* prefix) {
  std::vector<std::pair<size_t, std::string>> v;
  for (const auto& n : names) {
    const size_t k = episode_number(n, prefix);
    if (k != SIZE_MAX) v.emplace_back(k, n);
  }
  std::sort(v.begin(), v.end());
  std::vector<std::string> out;
  for (auto& p : v) out.push_back(p.second);
  return out;
}

}  // namespace

Data read_minari(const std::string& path, const std::vector<std::string>& obs_keys) {
  std::string file = path, meta_text;
  if (is_dir(path)) {
    file = path + "/data/main_data.hdf5";
    struct stat st {};
    if (stat(file.c_str(), &st) != 0)
      fail(LFD_E_FORMAT, "%s is a directory without data/main_data.hdf5 (not a Minari dataset)",
           path.c_str());
    const std::string meta = path + "/metadata.json";
    if (stat(meta.c_str(), &st) == 0) {
      if (!S_ISREG(st.st_mode))
        fail(LFD_E_IO, "%s is not a regular file", meta.c_str());
      meta_text = read_whole_file(meta);
    }
  }
  H5Reader r(file);
  nlohmann::json meta = meta_text.empty()
                            ? nlohmann::json::object()
                            : parse_python_json(meta_text, path + "/metadata.json", "the file");
  auto meta_string = [&](const char* key, std::string* out) {
    if (meta.is_object() && meta.contains(key) && meta[key].is_string()) {
      *out = meta[key].get<std::string>();
      return true;
    }
    return r.attribute("/", key, out);
  };
  const std::vector<std::string> eps = numbered(r.children("/"), "episode_");
  if (eps.empty())
    fail(LFD_E_FORMAT, "%s: no 'episode_N' group (not a Minari main_data.hdf5)", file.c_str());
  Data d;
  std::string action_space_text;
  nlohmann::json action_space;
  if (meta_string("action_space", &action_space_text))
    action_space = parse_python_json(action_space_text, file, "the action_space");
  const bool discrete = action_space.is_object() && action_space.value("type", "") == "Discrete";
  for (size_t i = 0; i < eps.size(); ++i) {
    const std::string g = eps[i];
    std::vector<Field> fields;
    Array obs = read_joined(r, g + "/observations", obs_keys, &fields);
    Array act = r.read(g + "/actions");
    Array rew = r.read(g + "/rewards");
    if (obs.shape.empty() || obs.rows() < 2)
      fail(LFD_E_FORMAT, "%s: '%s/observations' has fewer than 2 rows", file.c_str(), g.c_str());
    const size_t steps = obs.rows() - 1;
    if (i == 0) {
      d.obs_dim = static_cast<uint32_t>(obs.row_size());
      d.act_dim = static_cast<uint32_t>(act.shape.empty() ? 1 : act.row_size());
      d.fields = fields;
    }
    check_rows(obs, steps + 1, d.obs_dim, file, g + "/observations");
    check_rows(act, steps, d.act_dim, file, g + "/actions");
    check_rows(rew, steps, 1, file, g + "/rewards");
    Episode e;
    e.obs = std::move(obs.values);
    e.act = std::move(act.values);
    e.rew = std::move(rew.values);
    for (const char* key : {"terminations", "truncations"}) {
      if (!r.exists(g + "/" + key)) continue;
      Array a = r.read(g + "/" + key);
      check_rows(a, steps, 1, file, g + "/" + key);
      if (a.values.back() != 0.0f)
        e.end_flags |= key[1] == 'e' ? LFD_END_TERMINATED : LFD_END_TRUNCATED;
    }
    if (r.exists(g + "/infos/success")) {
      Array a = r.read(g + "/infos/success");
      if (a.values.empty() || a.values.size() % std::max<size_t>(1, a.rows()) != 0)
        fail(LFD_E_FORMAT, "%s: '%s/infos/success' is empty", file.c_str(), g.c_str());
      if (a.values.back() != 0.0f) e.end_flags |= LFD_END_SUCCESS;
    }
    d.episodes.push_back(std::move(e));
  }
  if (discrete) {
    d.n_actions = action_space.value("n", 0u);
    if (d.n_actions == 0 || d.act_dim != 1)
      fail(LFD_E_FORMAT, "%s: a Discrete action_space needs n > 0 and one action per step",
           file.c_str());
  } else if (action_space.is_object()) {
    box_bounds(action_space, d.act_dim, &d.act_low, &d.act_high);
  }
  std::string obs_space_text;
  if (meta_string("observation_space", &obs_space_text)) {
    nlohmann::json os = parse_python_json(obs_space_text, file, "the observation_space");
    box_bounds(os, d.obs_dim, &d.obs_low, &d.obs_high);
  }
  std::string id;
  if (meta_string("dataset_id", &id)) d.metadata["minari_dataset_id"] = id;
  std::string record;
  if (meta.is_object() && meta.contains("lfd") && meta["lfd"].is_string())
    record = meta["lfd"].get<std::string>();
  else
    r.attribute("/", "lfd", &record);
  if (!record.empty()) apply_lfd_record(record, d, file);
  return d;
}

void write_minari(const Data& d, const std::string& dir) {
  if (d.n_actions > 0 && d.act_dim != 1) fail(LFD_E_INTERNAL, "discrete with act_dim != 1");
  AtomicOutput out(dir, true);
  const std::string record = lfd_record(d);
  size_t total = 0;
  for (const Episode& e : d.episodes) total += e.steps();
  const std::string action_space =
      d.n_actions > 0 ? "{\"type\": \"Discrete\", \"dtype\": \"int64\", \"start\": 0, \"n\": " +
                            std::to_string(d.n_actions) + "}"
                      : box_json(d.act_low, d.act_high);
  const std::string observation_space = box_json(d.obs_low, d.obs_high);
  std::string id = "lfd/export-v0";
  auto it = d.metadata.find("minari_dataset_id");
  if (it != d.metadata.end()) id = it->second;
  if (mkdir((out.temp() + "/data").c_str(), 0755) != 0)
    fail(LFD_E_IO, "%s: cannot create data/: %s", dir.c_str(), std::strerror(errno));
  {
    H5Writer w(out.temp() + "/data/main_data.hdf5");
    for (size_t i = 0; i < d.episodes.size(); ++i) {
      const Episode& e = d.episodes[i];
      const std::string g = "episode_" + std::to_string(i);
      const size_t s = e.steps();
      w.group(g);
      w.write(g + "/observations", {s + 1, d.obs_dim}, e.obs.data());
      if (d.n_actions > 0) {
        std::vector<int64_t> a(e.act.begin(), e.act.end());
        w.write_int(g + "/actions", a);
      } else {
        w.write(g + "/actions", {s, d.act_dim}, e.act.data());
      }
      w.write(g + "/rewards", {s}, e.rew.data());
      std::vector<uint8_t> term(s, 0), trunc(s, 0), success(s, 0);
      term[s - 1] = (e.end_flags & LFD_END_TERMINATED) != 0;
      trunc[s - 1] = (e.end_flags & LFD_END_TRUNCATED) != 0;
      success[s - 1] = (e.end_flags & LFD_END_SUCCESS) != 0;
      w.write_bool(g + "/terminations", term);
      w.write_bool(g + "/truncations", trunc);
      w.write_bool(g + "/infos/success", success);
      w.attribute_int(g, "id", static_cast<int64_t>(i));
      w.attribute_int(g, "total_steps", static_cast<int64_t>(s));
    }
    w.attribute_int("/", "total_episodes", static_cast<int64_t>(d.episodes.size()));
    w.attribute_int("/", "total_steps", static_cast<int64_t>(total));
    w.attribute("/", "dataset_id", id);
    w.attribute("/", "action_space", action_space);
    w.attribute("/", "observation_space", observation_space);
    w.attribute("/", "lfd", record);
    w.close();
  }
  nlohmann::json m;
  m["dataset_id"] = id;
  m["total_episodes"] = d.episodes.size();
  m["total_steps"] = total;
  m["data_format"] = "hdf5";
  m["env_spec"] = nullptr;
  m["action_space"] = action_space;
  m["observation_space"] = observation_space;
  m["author"] = "lfd export";
  m["lfd"] = record;
  {
    std::FILE* f = std::fopen((out.temp() + "/metadata.json").c_str(), "wb");
    if (f == nullptr)
      fail(LFD_E_IO, "%s: cannot write metadata.json: %s", dir.c_str(), std::strerror(errno));
    const std::string text = m.dump(2);
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    if (std::fclose(f) != 0 || !ok) fail(LFD_E_IO, "%s: cannot write metadata.json", dir.c_str());
  }
  out.commit();
}

Data read_robomimic(const std::string& path, const std::vector<std::string>& obs_keys,
                    const std::vector<std::string>& masks) {
  H5Reader r(path);
  if (!r.is_group("data"))
    fail(LFD_E_FORMAT, "%s: no 'data' group (not a robomimic file)", path.c_str());
  const std::vector<std::string> demos = numbered(r.children("data"), "demo_");
  if (demos.empty()) fail(LFD_E_FORMAT, "%s: 'data' has no 'demo_N' group", path.c_str());
  // Level of each demo: the index of the first listed mask holding it.
  std::map<std::string, int32_t> level_of;
  for (size_t m = 0; m < masks.size(); ++m) {
    const std::string key = "mask/" + masks[m];
    if (!r.exists(key)) {
      std::string have;
      if (r.is_group("mask"))
        for (const auto& c : r.children("mask")) have += (have.empty() ? "" : ", ") + c;
      fail(LFD_E_FORMAT, "%s: the mask '%s' is missing (masks present: %s)", path.c_str(),
           masks[m].c_str(), have.empty() ? "none" : have.c_str());
    }
    for (const std::string& name : r.read_strings(key))
      level_of.emplace(name, static_cast<int32_t>(m));
  }
  Data d;
  bool first = true;
  for (const std::string& demo : demos) {
    int32_t level = 0;
    if (!masks.empty()) {
      auto it = level_of.find(demo);
      if (it == level_of.end()) continue;  // in none of the masks asked for
      level = it->second;
    }
    const std::string g = "data/" + demo;
    std::vector<Field> fields;
    Array obs = read_joined(r, g + "/obs", obs_keys, &fields);
    Array act = r.read(g + "/actions");
    const size_t n = act.rows();
    if (act.shape.empty() || n == 0)
      fail(LFD_E_FORMAT, "%s: '%s/actions' is empty", path.c_str(), g.c_str());
    if (first) {
      d.obs_dim = static_cast<uint32_t>(obs.row_size());
      d.act_dim = static_cast<uint32_t>(act.row_size());
      d.fields = fields;
    }
    check_rows(obs, n, d.obs_dim, path, g + "/obs");
    check_rows(act, n, d.act_dim, path, g + "/actions");
    Array rew;
    if (r.exists(g + "/rewards")) {
      rew = r.read(g + "/rewards");
      check_rows(rew, n, 1, path, g + "/rewards");
    } else {
      rew.values.assign(n, 0.0f);
    }
    bool done = false;
    if (r.exists(g + "/dones")) {
      Array dn = r.read(g + "/dones");
      check_rows(dn, n, 1, path, g + "/dones");
      done = dn.values.back() != 0.0f;
    }
    Episode e;
    e.level = level;
    // The final observation is next_obs's last row; without next_obs the
    // last row of obs is, and the last action and reward are dropped.
    size_t steps = n;
    std::vector<float> final_obs;
    if (r.exists(g + "/next_obs")) {
      std::vector<Field> unused;
      Array next = read_joined(r, g + "/next_obs", obs_keys, &unused);
      check_rows(next, n, d.obs_dim, path, g + "/next_obs");
      final_obs.assign(next.values.end() - d.obs_dim, next.values.end());
    } else {
      steps = n - 1;
      final_obs.assign(obs.values.begin() + steps * d.obs_dim,
                       obs.values.begin() + n * d.obs_dim);
    }
    if (steps == 0) continue;
    e.obs.assign(obs.values.begin(), obs.values.begin() + steps * d.obs_dim);
    e.obs.insert(e.obs.end(), final_obs.begin(), final_obs.end());
    e.act.assign(act.values.begin(), act.values.begin() + steps * d.act_dim);
    e.rew.assign(rew.values.begin(), rew.values.begin() + steps);
    // robomimic marks task completion with dones = 1 at the last step.
    e.end_flags = done ? (LFD_END_TERMINATED | LFD_END_SUCCESS) : LFD_END_TRUNCATED;
    d.episodes.push_back(std::move(e));
    first = false;
  }
  if (d.episodes.empty())
    fail(LFD_E_FORMAT, "%s: no demo is in the masks asked for", path.c_str());
  d.levels_given = !masks.empty();
  std::string env_args;
  if (r.attribute("data", "env_args", &env_args)) d.metadata["robomimic_env_args"] = env_args;
  return d;
}

}  // namespace lfd_interop
