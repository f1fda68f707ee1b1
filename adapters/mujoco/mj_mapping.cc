#include "mj_mapping.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "adapter_error.h"
#include "adapter_text.h"

namespace lfd_mujoco {

using lfd_adapter::AdapterError;
using lfd_adapter::format;

namespace {

[[noreturn]] void bad(int line, const std::string& msg) {
  throw AdapterError(LFD_E_FORMAT, format("mapping line %d: %s", line, msg.c_str()));
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

const char* type_word(int type) {
  switch (type) {
    case mjOBJ_BODY: return "body";
    case mjOBJ_SITE: return "site";
    case mjOBJ_GEOM: return "geom";
    case mjOBJ_JOINT: return "joint";
    case mjOBJ_ACTUATOR: return "actuator";
    case mjOBJ_SENSOR: return "sensor";
    default: return "object";
  }
}

int type_count(const mjModel* m, int type) {
  switch (type) {
    case mjOBJ_BODY: return m->nbody;
    case mjOBJ_SITE: return m->nsite;
    case mjOBJ_GEOM: return m->ngeom;
    case mjOBJ_JOINT: return m->njnt;
    case mjOBJ_ACTUATOR: return m->nu;
    case mjOBJ_SENSOR: return m->nsensor;
    default: return 0;
  }
}

// mj_name2id with a message that helps: the closest names and the valid ones.
int resolve(const mjModel* m, int type, const std::string& name, int line) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id >= 0) return id;
  std::vector<std::string> valid;
  for (int i = 0; i < type_count(m, type); ++i) {
    const char* n = mj_id2name(m, type, i);
    if (n != nullptr && *n != '\0') valid.emplace_back(n);
  }
  std::string msg = format("no %s named '%s' in the model", type_word(type), name.c_str());
  if (valid.empty()) {
    msg += format(" (it has no named %s)", type_word(type));
  } else {
    const std::vector<std::string> close = closest_names(name, valid, 3);
    if (!close.empty()) {
      msg += "; closest:";
      for (const std::string& c : close) msg += " '" + c + "'";
    }
    msg += format("; valid %s names:", type_word(type));
    const size_t shown = std::min<size_t>(valid.size(), 40);
    for (size_t i = 0; i < shown; ++i) msg += (i ? ", " : " ") + valid[i];
    if (shown < valid.size()) msg += format(", ... (%zu more)", valid.size() - shown);
  }
  bad(line, msg);
}

std::string where(int line) { return format("mapping line %d", line); }

// An object token; goal:NAME / const:NAME only where `goals` is given.
ObjRef parse_obj(const mjModel* m, const lfd_adapter::Goals* goals, const std::string& tok,
                 int line) {
  if (lfd_adapter::Goals::is_ref(tok)) {
    if (goals == nullptr)
      bad(line, format("'%s' has no velocity or orientation; a goal or constant is a point for "
                       "pos, relpos and distance",
                       tok.c_str()));
    ObjRef r;
    r.type = ObjRef::kGoal;
    r.id = goals->find_ref(tok, where(line));
    return r;
  }
  const size_t colon = tok.find(':');
  const std::string kind = colon == std::string::npos ? "" : tok.substr(0, colon);
  ObjRef r;
  if (kind == "body") {
    r.type = mjOBJ_BODY;
  } else if (kind == "site") {
    r.type = mjOBJ_SITE;
  } else if (kind == "geom") {
    r.type = mjOBJ_GEOM;
  } else {
    bad(line, format("'%s' is not an object; write body:NAME, site:NAME or geom:NAME%s",
                     tok.c_str(), goals ? " (or goal:NAME, const:NAME)" : ""));
  }
  r.id = resolve(m, r.type, tok.substr(colon + 1), line);
  return r;
}

double parse_number(const std::string& t, int line, const char* what) {
  double v = 0;
  if (!lfd_adapter::parse_finite(t, &v))
    bad(line, format("%s '%s' is not a finite number", what, t.c_str()));
  return v;
}

long parse_int(const std::string& t, int line, const char* what, long lo, long hi) {
  long v = 0;
  if (!lfd_adapter::parse_long(t, &v) || v < lo || v > hi)
    bad(line, format("%s '%s' is not an integer in [%ld, %ld]", what, t.c_str(), lo, hi));
  return v;
}

const double* obj_pos(const mjData* d, const ObjRef& r) {
  switch (r.type) {
    case mjOBJ_SITE: return d->site_xpos + 3 * r.id;
    case mjOBJ_GEOM: return d->geom_xpos + 3 * r.id;
    default: return d->xpos + 3 * r.id;
  }
}

// The position of r over the axes: out[k] for axis axes.axis[k].
void point(const mjData* d, const lfd_adapter::Goals* goals, const ObjRef& r,
           const lfd_adapter::Axes& axes, double* out) {
  if (r.type == ObjRef::kGoal) {
    goals->point(static_cast<size_t>(r.id), axes, out);
    return;
  }
  const double* p = obj_pos(d, r);
  for (int k = 0; k < axes.n; ++k) out[k] = p[axes.axis[k]];
}

// Parses a quantity at tok[*pos]. `scalar`: the context needs one value
// (list quantities take one name, and a vector needs one axis).
Quantity parse_quantity(const mjModel* m, const lfd_adapter::Goals& goals,
                        const std::vector<std::string>& tok, size_t* pos, bool scalar, int line) {
  size_t p = *pos;
  if (p >= tok.size()) bad(line, "a quantity is missing (qpos, qvel, sensor, pos, ...)");
  Quantity q;
  const size_t first = p;
  const std::string word = tok[p++];
  auto need = [&](const char* what) -> const std::string& {
    if (p >= tok.size()) bad(line, format("'%s' needs %s", word.c_str(), what));
    return tok[p++];
  };
  bool axes_given = false;
  auto take_axes = [&] {
    if (p < tok.size() && lfd_adapter::is_axes(tok[p])) {
      q.axes = lfd_adapter::parse_axes(tok[p++]);
      axes_given = true;
    }
    q.size = static_cast<uint32_t>(q.axes.n);
  };
  // A goal or constant as a point: 3 values, or one per axis selected.
  auto check_goal = [&](const ObjRef& r) {
    if (r.type == ObjRef::kGoal)
      goals.check_point(static_cast<size_t>(r.id), q.axes, where(line));
  };
  q.goals = &goals;
  if (word == "qpos" || word == "qvel") {
    q.kind = word == "qpos" ? Quantity::kQpos : Quantity::kQvel;
    do {
      const int j = resolve(m, mjOBJ_JOINT, need("a joint name"), line);
      const int type = m->jnt_type[j];
      const int nq = type == mjJNT_FREE ? 7 : type == mjJNT_BALL ? 4 : 1;
      const int nv = type == mjJNT_FREE ? 6 : type == mjJNT_BALL ? 3 : 1;
      const int adr = q.kind == Quantity::kQpos ? m->jnt_qposadr[j] : m->jnt_dofadr[j];
      for (int k = 0; k < (q.kind == Quantity::kQpos ? nq : nv); ++k) q.idx.push_back(adr + k);
    } while (!scalar && p < tok.size());
  } else if (word == "sensor") {
    q.kind = Quantity::kSensor;
    do {
      const int s = resolve(m, mjOBJ_SENSOR, need("a sensor name"), line);
      for (int k = 0; k < m->sensor_dim[s]; ++k) q.idx.push_back(m->sensor_adr[s] + k);
    } while (!scalar && p < tok.size());
  } else if (word == "ctrl") {
    q.kind = Quantity::kCtrl;  // resolved once the action is known
    if (scalar) bad(line, "'ctrl' is not a scalar; use it in an obs line");
  } else if (word == "time") {
    q.kind = Quantity::kTime;
  } else if (word == "pos") {
    q.kind = Quantity::kPos;
    q.a = parse_obj(m, &goals, need("an object (body:NAME, site:NAME, geom:NAME, goal:NAME)"),
                    line);
    take_axes();
    if (q.a.type == ObjRef::kGoal && !axes_given &&
        goals.size(static_cast<size_t>(q.a.id)) != 3) {
      q.whole_goal = true;  // a goal of other than 3 values: all of them, in order
      q.size = goals.size(static_cast<size_t>(q.a.id));
    } else {
      check_goal(q.a);
    }
  } else if (word == "linvel" || word == "angvel") {
    q.kind = word == "linvel" ? Quantity::kLinVel : Quantity::kAngVel;
    q.a = parse_obj(m, nullptr, need("an object (body:NAME, site:NAME, geom:NAME)"), line);
    take_axes();
  } else if (word == "quat") {
    q.kind = Quantity::kQuat;
    q.a = parse_obj(m, nullptr, need("an object (body:NAME, site:NAME, geom:NAME)"), line);
    q.size = 4;
  } else if (word == "relpos" || word == "distance") {
    q.kind = word == "relpos" ? Quantity::kRelPos : Quantity::kDistance;
    q.a = parse_obj(m, &goals, need("two objects"), line);
    q.b = parse_obj(m, &goals, need("two objects"), line);
    take_axes();
    if (q.kind == Quantity::kDistance) q.size = 1;
    check_goal(q.a);
    check_goal(q.b);
  } else {
    bad(line, format("unknown quantity '%s'; expected qpos, qvel, sensor, ctrl, time, pos, "
                     "quat, linvel, angvel, relpos or distance",
                     word.c_str()));
  }
  if (q.kind == Quantity::kQpos || q.kind == Quantity::kQvel || q.kind == Quantity::kSensor)
    q.size = static_cast<uint32_t>(q.idx.size());
  for (size_t i = first; i < p; ++i) q.text += (i > first ? " " : "") + tok[i];
  if (scalar && q.size != 1)
    bad(line, format("'%s' has %u values; a single value is needed here (pick an axis, e.g. "
                     "'pos body:torso z')",
                     q.text.c_str(), q.size));
  *pos = p;
  return q;
}

Condition parse_condition(const std::vector<std::string>& tok, size_t* pos, int line) {
  size_t p = *pos;
  if (p >= tok.size()) bad(line, "a condition is missing (below V, above V, outside LO HI, inside LO HI)");
  const std::string w = tok[p++];
  Condition c;
  if (w == "below" || w == "above") {
    c.kind = w == "below" ? Condition::kBelow : Condition::kAbove;
    if (p >= tok.size()) bad(line, format("'%s' needs a value", w.c_str()));
    c.lo = c.hi = parse_number(tok[p++], line, "value");
  } else if (w == "outside" || w == "inside") {
    c.kind = w == "outside" ? Condition::kOutside : Condition::kInside;
    if (p + 2 > tok.size()) bad(line, format("'%s' needs two values LO HI", w.c_str()));
    c.lo = parse_number(tok[p++], line, "LO");
    c.hi = parse_number(tok[p++], line, "HI");
    if (!(c.lo <= c.hi)) bad(line, format("LO %g is above HI %g", c.lo, c.hi));
  } else {
    bad(line, format("unknown condition '%s'; expected below, above, outside or inside",
                     w.c_str()));
  }
  *pos = p;
  return c;
}

void expect_end(const std::vector<std::string>& tok, size_t p, int line) {
  if (p < tok.size()) bad(line, format("unexpected '%s' at the end of the line", tok[p].c_str()));
}

}  // namespace

std::vector<std::string> closest_names(const std::string& name,
                                       const std::vector<std::string>& valid, size_t max) {
  std::vector<std::pair<size_t, std::string>> scored;
  const size_t limit = std::max<size_t>(2, name.size() / 3);
  for (const std::string& v : valid) {
    const size_t dist = edit_distance(name, v);
    const bool contains = !name.empty() && (v.find(name) != std::string::npos ||
                                            name.find(v) != std::string::npos);
    if (dist <= limit || contains) scored.emplace_back(dist, v);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (size_t i = 0; i < scored.size() && i < max; ++i) out.push_back(scored[i].second);
  return out;
}

void Quantity::eval(const mjModel* m, const mjData* d, double* out) const {
  switch (kind) {
    case kQpos:
      for (size_t i = 0; i < idx.size(); ++i) out[i] = d->qpos[idx[i]];
      return;
    case kQvel:
      for (size_t i = 0; i < idx.size(); ++i) out[i] = d->qvel[idx[i]];
      return;
    case kSensor:
      for (size_t i = 0; i < idx.size(); ++i) out[i] = d->sensordata[idx[i]];
      return;
    case kCtrl:
      for (size_t i = 0; i < idx.size(); ++i) out[i] = d->ctrl[idx[i]];
      return;
    case kTime:
      out[0] = d->time;
      return;
    case kPos: {
      if (whole_goal) {
        const double* v = goals->value(static_cast<size_t>(a.id));
        for (uint32_t i = 0; i < size; ++i) out[i] = v[i];
        return;
      }
      point(d, goals, a, axes, out);
      return;
    }
    case kRelPos: {
      double pa[3], pb[3];
      point(d, goals, a, axes, pa);
      point(d, goals, b, axes, pb);
      for (int i = 0; i < axes.n; ++i) out[i] = pb[i] - pa[i];
      return;
    }
    case kDistance: {
      double pa[3], pb[3], s = 0.0;
      point(d, goals, a, axes, pa);
      point(d, goals, b, axes, pb);
      for (int i = 0; i < axes.n; ++i) s += (pb[i] - pa[i]) * (pb[i] - pa[i]);
      out[0] = std::sqrt(s);
      return;
    }
    case kQuat: {
      if (a.type == mjOBJ_BODY) {
        for (int i = 0; i < 4; ++i) out[i] = d->xquat[4 * a.id + i];
      } else {
        const double* mat = a.type == mjOBJ_SITE ? d->site_xmat + 9 * a.id
                                                 : d->geom_xmat + 9 * a.id;
        mju_mat2Quat(out, mat);  // pure math, cannot raise mju_error
      }
      return;
    }
    case kLinVel:
    case kAngVel: {
      // [angular, linear] in the world frame at the object's position. The
      // object type is always valid here, so MuJoCo raises no error.
      double v[6];
      mj_objectVelocity(m, d, a.type, a.id, v, 0);
      const int base = kind == kLinVel ? 3 : 0;
      for (int i = 0; i < axes.n; ++i) out[i] = v[base + axes.axis[i]];
      return;
    }
  }
}

double Quantity::scalar(const mjModel* m, const mjData* d) const {
  double v[7];  // scalars come from quantities of at most 7 values (size 1 here)
  eval(m, d, v);
  return v[0];
}

bool Condition::holds(double v) const {
  switch (kind) {
    case kBelow: return v < lo;
    case kAbove: return v > lo;
    case kOutside: return v < lo || v > hi;
    case kInside: return v >= lo && v <= hi;
  }
  return false;
}

Mapping::Mapping(const char* text, const mjModel* m) : m_(m) {
  if (text == nullptr) lfd_adapter::raise(LFD_E_INVALID_ARGUMENT, "mapping text is NULL");
  if (m == nullptr) lfd_adapter::raise(LFD_E_INVALID_ARGUMENT, "model is NULL");
  int line = 0;
  for (const lfd_adapter::TextLine& l : lfd_adapter::split_lines(text)) {
    line = l.number;
    parse_line(l.tokens, line);
  }
  if (obs_.empty()) bad(line, "the mapping has no 'obs' line; at least one is needed");
  if (actuators_.empty()) bad(line, "the mapping has no 'action' line; at least one is needed");

  // Layout: ctrl quantities now know the action; fields are contiguous.
  size_t max_size = 7;
  for (ObsPart& part : obs_) {
    if (part.q.kind == Quantity::kCtrl) {
      part.q.idx = actuators_;
      part.q.size = static_cast<uint32_t>(actuators_.size());
    }
    part.offset = obs_dim_;
    lfd_adapter::Field& f = fields_[part.field];
    if (f.size == 0) f.offset = obs_dim_;
    f.size += part.q.size;
    obs_dim_ += part.q.size;
    max_size = std::max<size_t>(max_size, part.q.size);
  }
  tmp_.assign(max_size, 0.0);
  bool any_limited = false;
  for (int a : actuators_) any_limited = any_limited || m->actuator_ctrllimited[a];
  if (any_limited) {
    for (int a : actuators_) {
      const bool lim = m->actuator_ctrllimited[a];
      low_.push_back(lim ? static_cast<float>(m->actuator_ctrlrange[2 * a]) : -FLT_MAX);
      high_.push_back(lim ? static_cast<float>(m->actuator_ctrlrange[2 * a + 1]) : FLT_MAX);
    }
  }
  snap_.assign(reward_.size(), 0.0);
}

void Mapping::parse_line(const std::vector<std::string>& tok, int line) {
  const std::string& key = tok[0];
  size_t p = 1;
  if (key == "obs") {
    if (tok.size() < 3) bad(line, "expected 'obs FIELD QUANTITY ...'");
    const std::string& field = tok[1];
    p = 2;
    ObsPart part;
    part.q = parse_quantity(m_, *goals_, tok, &p, false, line);
    expect_end(tok, p, line);
    if (!fields_.empty() && fields_.back().name == field) {
      // Adjacent lines with one field name make one field.
    } else {
      for (const lfd_adapter::Field& f : fields_)
        if (f.name == field)
          bad(line, format("field '%s' is defined again; the lines of one field must be "
                           "adjacent",
                           field.c_str()));
      if (field.size() >= LFD_NAME_MAX) bad(line, format("field name '%s' is too long", field.c_str()));
      lfd_adapter::Field f;
      f.name = field;
      fields_.push_back(f);
    }
    // Sizes and offsets are laid out at the end (ctrl's size needs the action).
    part.field = fields_.size() - 1;
    obs_.push_back(part);
  } else if (key == "action") {
    if (tok.size() < 2) bad(line, "expected 'action ACTUATOR ...' or 'action *'");
    std::vector<int> ids;
    if (tok.size() == 2 && tok[1] == "*") {
      for (int a = 0; a < m_->nu; ++a) ids.push_back(a);
      if (ids.empty()) bad(line, "'action *': the model has no actuator");
    } else {
      for (size_t i = 1; i < tok.size(); ++i) ids.push_back(resolve(m_, mjOBJ_ACTUATOR, tok[i], line));
    }
    for (int a : ids) {
      if (std::find(actuators_.begin(), actuators_.end(), a) != actuators_.end()) {
        const char* n = mj_id2name(m_, mjOBJ_ACTUATOR, a);
        bad(line, format("actuator '%s' is mapped twice", n ? n : "?"));
      }
      actuators_.push_back(a);
    }
  } else if (key == "reward") {
    if (tok.size() < 3) bad(line, "expected 'reward WEIGHT TERM ...'");
    RewardTerm t;
    t.weight = parse_number(tok[1], line, "weight");
    p = 2;
    const std::string& term = tok[2];
    if (term == "alive") {
      t.kind = RewardTerm::kAlive;
      p = 3;
    } else if (term == "ctrl_sq") {
      t.kind = RewardTerm::kCtrlSq;
      p = 3;
    } else if (term == "velocity") {
      t.kind = RewardTerm::kVelocity;
      p = 3;
      if (p >= tok.size()) bad(line, "'velocity' needs an object and an axis");
      t.q.kind = Quantity::kPos;
      t.q.a = parse_obj(m_, nullptr, tok[p++], line);
      if (p >= tok.size() || tok[p].size() != 1 || !lfd_adapter::is_axes(tok[p]))
        bad(line, "'velocity' needs one axis (x, y or z) after the object");
      t.q.axes = lfd_adapter::parse_axes(tok[p++]);
      t.q.size = 1;
      t.slot = static_cast<int>(reward_.size());
    } else if (term == "when") {
      t.kind = RewardTerm::kWhen;
      p = 3;
      t.q = parse_quantity(m_, *goals_, tok, &p, true, line);
      t.cond = parse_condition(tok, &p, line);
    } else {
      t.kind = RewardTerm::kValue;
      t.q = parse_quantity(m_, *goals_, tok, &p, true, line);
    }
    expect_end(tok, p, line);
    reward_.push_back(t);
  } else if (key == "terminate" || key == "success") {
    Check c;
    c.line = line;
    c.q = parse_quantity(m_, *goals_, tok, &p, true, line);
    c.cond = parse_condition(tok, &p, line);
    expect_end(tok, p, line);
    (key == "terminate" ? terminate_ : success_).push_back(c);
  } else if (key == "horizon") {
    if (tok.size() != 2) bad(line, "expected 'horizon STEPS'");
    if (horizon_line_) bad(line, format("horizon is given again (first on line %d)", horizon_line_));
    horizon_line_ = line;
    horizon_ = static_cast<uint32_t>(parse_int(tok[1], line, "horizon", 0, 100000000));
  } else if (key == "frame_skip") {
    if (tok.size() != 2) bad(line, "expected 'frame_skip N'");
    if (frame_skip_line_)
      bad(line, format("frame_skip is given again (first on line %d)", frame_skip_line_));
    frame_skip_line_ = line;
    frame_skip_ = static_cast<int>(parse_int(tok[1], line, "frame_skip", 1, 1000));
  } else if (key == "const" || key == "goal") {
    goals_->parse(tok, where(line));
  } else if (key == "success_hold") {
    hold_.parse(tok, where(line));
  } else {
    bad(line, format("unknown keyword '%s'; expected obs, action, reward, terminate, success, "
                     "success_hold, const, goal, horizon or frame_skip",
                     key.c_str()));
  }
}

void Mapping::observe(const mjData* d, float* obs) const {
  for (const ObsPart& part : obs_) {
    double* v = tmp_.data();
    part.q.eval(m_, d, v);
    float* o = obs + part.offset;
    for (uint32_t i = 0; i < part.q.size; ++i) o[i] = static_cast<float>(v[i]);
  }
}

void Mapping::apply(const float* act, mjData* d) const {
  for (size_t k = 0; k < actuators_.size(); ++k) d->ctrl[actuators_[k]] = act[k];
}

void Mapping::snapshot(const mjData* d) {
  snap_time_ = d->time;
  for (const RewardTerm& t : reward_)
    if (t.kind == RewardTerm::kVelocity) snap_[t.slot] = t.q.scalar(m_, d);
}

float Mapping::reward(const mjData* d, const float* act) const {
  double r = 0.0;
  const double dt = d->time - snap_time_;
  for (const RewardTerm& t : reward_) {
    switch (t.kind) {
      case RewardTerm::kAlive:
        r += t.weight;
        break;
      case RewardTerm::kCtrlSq: {
        double s = 0.0;
        for (size_t k = 0; k < actuators_.size(); ++k)
          s += static_cast<double>(act[k]) * static_cast<double>(act[k]);
        r += t.weight * s;
        break;
      }
      case RewardTerm::kVelocity:
        if (dt > 0.0) r += t.weight * (t.q.scalar(m_, d) - snap_[t.slot]) / dt;
        break;
      case RewardTerm::kWhen:
        if (t.cond.holds(t.q.scalar(m_, d))) r += t.weight;
        break;
      case RewardTerm::kValue:
        r += t.weight * t.q.scalar(m_, d);
        break;
    }
  }
  return static_cast<float>(r);
}

uint32_t Mapping::end_flags(const mjData* d) {
  uint32_t flags = 0;
  for (const Check& c : terminate_)
    if (c.cond.holds(c.q.scalar(m_, d))) flags |= LFD_END_TERMINATED;
  if (!success_.empty()) {
    bool any = false;
    for (const Check& c : success_) any = any || c.cond.holds(c.q.scalar(m_, d));
    if (hold_.update(any)) flags |= LFD_END_SUCCESS | LFD_END_TERMINATED;
  }
  return flags;
}

void Mapping::get_state(double* out) const {
  if (hold_.state_dim() > 0) hold_.get_state(out);
  goals_->get_state(out + hold_.state_dim());
}

void Mapping::check_state(const double* in) const {
  lfd_adapter::SuccessHold hold = hold_;
  if (hold.state_dim() > 0) hold.set_state(in);
  lfd_adapter::Goals goals = *goals_;
  goals.set_state(in + hold_.state_dim());
}

void Mapping::set_state(const double* in) {
  check_state(in);
  if (hold_.state_dim() > 0) hold_.set_state(in);
  goals_->set_state(in + hold_.state_dim());
}

}  // namespace lfd_mujoco
