// CSV, one row per step (docs/interop.md "CSV"):
//   # lfd {record}                        (optional first line)
//   episode,step,level,end_flags,reward,obs_0..obs_{d-1},act_0..act_{a-1}
// Each episode ends with a row whose action and reward cells are empty: its
// final observation, with the episode's end flags.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "formats.h"

namespace lfd_interop {

namespace {

std::vector<std::string> split_row(const std::string& line) {
  std::vector<std::string> cells;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    std::string c = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    while (!c.empty() && (c.back() == '\r' || c.back() == ' ')) c.pop_back();
    size_t lead = 0;
    while (lead < c.size() && c[lead] == ' ') ++lead;
    cells.push_back(c.substr(lead));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

bool parse_float(const std::string& s, float* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const float v = std::strtof(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return false;
  *out = v;
  return true;
}

bool parse_int(const std::string& s, long long* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (end != s.c_str() + s.size() || errno != 0) return false;
  *out = v;
  return true;
}

}  // namespace

Data read_csv_text(const std::string& text, const std::string& where) {
  const char* w = where.c_str();
  std::istringstream in(text);
  std::string line, record;
  size_t line_no = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    if (line[0] == '#') {
      if (line.compare(0, 6, "# lfd ") == 0 && record.empty()) record = line.substr(6);
      continue;
    }
    header = split_row(line);
    break;
  }
  if (header.empty()) fail(LFD_E_FORMAT, "%s: no header row", w);
  int c_episode = -1, c_level = -1, c_flags = -1, c_reward = -1;
  std::vector<int> c_obs, c_act;
  for (size_t i = 0; i < header.size(); ++i) {
    const std::string& h = header[i];
    const int col = static_cast<int>(i);
    if (h == "episode") c_episode = col;
    else if (h == "level") c_level = col;
    else if (h == "end_flags") c_flags = col;
    else if (h == "reward") c_reward = col;
    else if (h == "step") {}
    else if (h.compare(0, 4, "obs_") == 0 || h.compare(0, 4, "act_") == 0) {
      long long k = -1;
      std::vector<int>& v = h[0] == 'o' ? c_obs : c_act;
      if (!parse_int(h.substr(4), &k) || k != static_cast<long long>(v.size()))
        fail(LFD_E_FORMAT, "%s: header column '%s' is out of order (expected %s%zu)", w,
             h.c_str(), h[0] == 'o' ? "obs_" : "act_", v.size());
      v.push_back(col);
    } else {
      fail(LFD_E_FORMAT, "%s: unknown header column '%s' (expected episode, step, level, "
           "end_flags, reward, obs_<i>, act_<i>)", w, h.c_str());
    }
  }
  if (c_episode < 0 || c_obs.empty() || c_act.empty())
    fail(LFD_E_FORMAT, "%s: the header needs the columns episode, obs_0.. and act_0..", w);
  Data d;
  d.obs_dim = static_cast<uint32_t>(c_obs.size());
  d.act_dim = static_cast<uint32_t>(c_act.size());
  d.levels_given = c_level >= 0;
  long long current = -1;
  bool closed = true;
  Episode e;
  auto finish = [&](bool have_final) {
    if (!have_final) {
      // No final row: the last row's observation is the final one.
      if (e.rew.empty()) return;
      e.rew.pop_back();
      e.act.resize(e.act.size() - d.act_dim);
    }
    if (!e.rew.empty()) d.episodes.push_back(e);
    e = Episode();
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r" || line[0] == '#') continue;
    const std::vector<std::string> cells = split_row(line);
    if (cells.size() != header.size())
      fail(LFD_E_FORMAT, "%s: line %zu has %zu cells, the header %zu", w, line_no, cells.size(),
           header.size());
    long long ep = 0;
    if (!parse_int(cells[c_episode], &ep))
      fail(LFD_E_FORMAT, "%s: line %zu: episode '%s' is not an integer", w, line_no,
           cells[c_episode].c_str());
    if (ep != current) {
      if (ep < current)
        fail(LFD_E_FORMAT, "%s: line %zu: episode %lld comes after %lld (rows of an episode "
             "must be together, in order)", w, line_no, ep, current);
      if (!closed) finish(false);
      current = ep;
      closed = false;
    } else if (closed) {
      fail(LFD_E_FORMAT, "%s: line %zu: episode %lld continues after its final row", w, line_no,
           ep);
    }
    const bool final_row = cells[c_act[0]].empty();
    for (size_t j = 0; j < c_obs.size(); ++j) {
      float v = 0;
      if (!parse_float(cells[c_obs[j]], &v))
        fail(LFD_E_FORMAT, "%s: line %zu: obs_%zu '%s' is not a number", w, line_no, j,
             cells[c_obs[j]].c_str());
      e.obs.push_back(v);
    }
    long long level = 0, flags = 0;
    if (c_level >= 0 && !cells[c_level].empty() && !parse_int(cells[c_level], &level))
      fail(LFD_E_FORMAT, "%s: line %zu: level '%s' is not an integer", w, line_no,
           cells[c_level].c_str());
    if (level < -1 || level > 1000)
      fail(LFD_E_FORMAT, "%s: line %zu: level %lld is outside -1..1000", w, line_no, level);
    e.level = static_cast<int32_t>(level);
    if (c_flags >= 0 && !cells[c_flags].empty() &&
        (!parse_int(cells[c_flags], &flags) || flags < 0 || flags > 0xffff))
      fail(LFD_E_FORMAT, "%s: line %zu: end_flags '%s' is not a small integer", w, line_no,
           cells[c_flags].c_str());
    e.end_flags = static_cast<uint32_t>(flags);
    if (final_row) {
      for (int c : c_act)
        if (!cells[c].empty())
          fail(LFD_E_FORMAT, "%s: line %zu: a final row (act_0 empty) has other actions", w,
               line_no);
      if (e.rew.empty())
        fail(LFD_E_FORMAT, "%s: line %zu: episode %lld has a final row but no step", w, line_no,
             ep);
      finish(true);
      closed = true;
      continue;
    }
    for (size_t j = 0; j < c_act.size(); ++j) {
      float v = 0;
      if (!parse_float(cells[c_act[j]], &v))
        fail(LFD_E_FORMAT, "%s: line %zu: act_%zu '%s' is not a number", w, line_no, j,
             cells[c_act[j]].c_str());
      e.act.push_back(v);
    }
    float r = 0;
    if (c_reward >= 0 && !cells[c_reward].empty() && !parse_float(cells[c_reward], &r))
      fail(LFD_E_FORMAT, "%s: line %zu: reward '%s' is not a number", w, line_no,
           cells[c_reward].c_str());
    e.rew.push_back(r);
  }
  if (!closed) finish(false);
  if (d.episodes.empty()) fail(LFD_E_FORMAT, "%s: no episode has a step", w);
  if (!record.empty()) apply_lfd_record(record, d, where);
  return d;
}

Data read_csv(const std::string& path) { return read_csv_text(read_whole_file(path), path); }

void write_csv(const Data& d, const std::string& path) {
  AtomicOutput out(path);
  std::FILE* f = std::fopen(out.temp().c_str(), "wb");
  if (f == nullptr) fail(LFD_E_IO, "%s: cannot write: %s", path.c_str(), std::strerror(errno));
  std::string text = "# lfd " + lfd_record(d) + "\nepisode,step,level,end_flags,reward";
  for (uint32_t j = 0; j < d.obs_dim; ++j) text += ",obs_" + std::to_string(j);
  for (uint32_t j = 0; j < d.act_dim; ++j) text += ",act_" + std::to_string(j);
  text += "\n";
  bool ok = true;
  for (size_t i = 0; i < d.episodes.size(); ++i) {
    const Episode& e = d.episodes[i];
    for (size_t t = 0; t <= e.steps(); ++t) {
      const bool last = t == e.steps();
      text += std::to_string(i) + "," + std::to_string(t) + "," + std::to_string(e.level) + "," +
              (last ? std::to_string(e.end_flags) : std::string()) + "," +
              (last ? std::string() : float_text(e.rew[t]));
      for (uint32_t j = 0; j < d.obs_dim; ++j) text += "," + float_text(e.obs[t * d.obs_dim + j]);
      for (uint32_t j = 0; j < d.act_dim; ++j)
        text += "," + (last ? std::string() : float_text(e.act[t * d.act_dim + j]));
      text += "\n";
    }
    if (text.size() > (1u << 20)) {
      ok = ok && std::fwrite(text.data(), 1, text.size(), f) == text.size();
      text.clear();
    }
  }
  ok = ok && std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) fail(LFD_E_IO, "%s: cannot write (disk full?)", path.c_str());
  out.commit();
}

}  // namespace lfd_interop
