#include "bt_mapping.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "adapter_error.h"
#include "adapter_text.h"

namespace lfd_bullet {

namespace {

using lfd_adapter::raise;

class Line {
 public:
  Line(int number, const std::vector<std::string>& tokens) : n_(number), tok_(tokens) {}

  int number() const { return n_; }
  size_t size() const { return tok_.size(); }
  const std::string& at(size_t i, const char* what) const {
    if (i >= tok_.size())
      raise(LFD_E_FORMAT, "mapping line %d ('%s'): missing %s", n_, joined().c_str(), what);
    return tok_[i];
  }
  [[noreturn]] void fail(const std::string& msg) const {
    raise(LFD_E_FORMAT, "%s: %s", where().c_str(), msg.c_str());
  }
  // "mapping line 3 ('goal g 1 2')": the prefix of every message.
  std::string where() const {
    return lfd_adapter::format("mapping line %d ('%s')", n_, joined().c_str());
  }
  void expect_size(size_t min, size_t max, const char* usage) const {
    if (tok_.size() < min || tok_.size() > max) fail(std::string("expected: ") + usage);
  }
  double number(size_t i, const char* what) const {
    const std::string& s = at(i, what);
    double v = 0;
    if (!lfd_adapter::parse_finite(s, &v))
      fail("expected a finite number for " + std::string(what) + ", got '" + s + "'");
    return v;
  }
  int integer(size_t i, const char* what, long min, long max) const {
    const std::string& s = at(i, what);
    long v = 0;
    if (!lfd_adapter::parse_long(s, &v) || v < min || v > max)
      fail(lfd_adapter::format("expected an integer in %ld..%ld for %s, got '%s'", min, max, what,
                               s.c_str()));
    return static_cast<int>(v);
  }
  BodyRef body(size_t i) const {
    const std::string& s = at(i, "a body (obj:<index> or user:<user index>)");
    BodyRef r;
    r.text = s;
    std::string num;
    if (s.compare(0, 4, "obj:") == 0) {
      num = s.substr(4);
    } else if (s.compare(0, 5, "user:") == 0) {
      r.by_user_index = true;
      num = s.substr(5);
    } else {
      fail("expected a body as obj:<index> or user:<user index>, got '" + s + "'");
    }
    char* end = nullptr;
    const long v = std::strtol(num.c_str(), &end, 10);
    if (num.empty() || *end != '\0' || v < (r.by_user_index ? -1000000000L : 0) || v > 1000000000L)
      fail("bad body index in '" + s + "'");
    r.index = static_cast<int>(v);
    return r;
  }
  // An optional axis selection at token i (default xyz), the last token.
  lfd_adapter::Axes axes_at(size_t i) const {
    if (i >= tok_.size()) return lfd_adapter::Axes();
    if (!lfd_adapter::is_axes(tok_[i]))
      fail("expected an axis selection such as x, xy or xyz, got '" + tok_[i] + "'");
    if (i + 1 < tok_.size()) fail("unexpected '" + tok_[i + 1] + "' at the end of the line");
    return lfd_adapter::parse_axes(tok_[i]);
  }
  // A target at token i: three numbers x y z, goal:NAME / const:NAME, or a
  // body; *next receives the index of the token after it.
  Target target(size_t i, const lfd_adapter::Goals& goals, size_t* next) const {
    const std::string& s = at(i, "a target (x y z, goal:NAME, const:NAME or a body)");
    Target t;
    if (lfd_adapter::Goals::is_ref(s)) {
      t.kind = Target::kGoal;
      t.goal = goals.find_ref(s, where());
      *next = i + 1;
    } else if (s.compare(0, 4, "obj:") == 0 || s.compare(0, 5, "user:") == 0) {
      t.kind = Target::kBody;
      t.body = body(i);
      *next = i + 1;
    } else {
      t.kind = Target::kPoint;
      t.point[0] = number(i, "the point's x");
      t.point[1] = number(i + 1, "the point's y");
      t.point[2] = number(i + 2, "the point's z");
      *next = i + 3;
    }
    return t;
  }
  int axis(size_t i) const {
    const std::string& s = at(i, "an axis (x, y or z)");
    if (s == "x") return 0;
    if (s == "y") return 1;
    if (s == "z") return 2;
    fail("expected an axis x, y or z, got '" + s + "'");
  }

 private:
  std::string joined() const {
    std::string j;
    for (const std::string& t : tok_) j += (j.empty() ? "" : " ") + t;
    return j;
  }
  int n_;
  std::vector<std::string> tok_;
};

// "pos", "quat", "vel", "angvel", optionally ".x/.y/.z" (not for quat).
void parse_quantity(const Line& l, const std::string& s, Quantity* q, int* component,
                    bool allow_vector) {
  std::string base = s;
  *component = -1;
  const size_t dot = s.find('.');
  if (dot != std::string::npos) {
    base = s.substr(0, dot);
    const std::string c = s.substr(dot + 1);
    if (c == "x")
      *component = 0;
    else if (c == "y")
      *component = 1;
    else if (c == "z")
      *component = 2;
    else
      l.fail("expected a component .x, .y or .z in '" + s + "'");
  }
  if (base == "pos")
    *q = Quantity::kPos;
  else if (base == "vel")
    *q = Quantity::kVel;
  else if (base == "angvel")
    *q = Quantity::kAngVel;
  else if (base == "quat" && *component < 0 && allow_vector)
    *q = Quantity::kQuat;
  else
    l.fail("expected a quantity pos, vel, angvel" + std::string(allow_vector ? ", quat" : "") +
           " (with .x/.y/.z" + (allow_vector ? " optional" : "") + "), got '" + s + "'");
  if (!allow_vector && *component < 0)
    l.fail("a condition needs one component, as in " + base + ".z");
}

// A goal target must be a point over the axes (3 values, or one per axis).
void check_target(const Line& l, const Target& t, const lfd_adapter::Axes& axes,
                  const lfd_adapter::Goals& goals) {
  if (t.kind == Target::kGoal) goals.check_point(static_cast<size_t>(t.goal), axes, l.where());
}

}  // namespace

uint32_t obs_size(const ObsTerm& t) {
  if (t.component >= 0) return 1;
  switch (t.quantity) {
    case Quantity::kGoal:
      return t.goal_size;
    case Quantity::kQuat:
      return 4;
    case Quantity::kJointPos:
    case Quantity::kJointVel:
      return 1;
    default:
      return 3;
  }
}

Mapping parse_mapping(const std::string& text) {
  Mapping m;
  bool seen_timestep = false, seen_substeps = false, seen_horizon = false;
  for (const lfd_adapter::TextLine& text_line : lfd_adapter::split_lines(text)) {
    const std::vector<std::string>& tokens = text_line.tokens;
    const Line l(text_line.number, tokens);
    const std::string& kw = tokens[0];
    if (kw == "timestep") {
      l.expect_size(2, 2, "timestep <seconds>");
      if (seen_timestep) l.fail("timestep given twice");
      seen_timestep = true;
      m.timestep = l.number(1, "the timestep");
      if (!(m.timestep > 0 && m.timestep <= 1.0)) l.fail("the timestep must be in (0, 1] s");
    } else if (kw == "substeps") {
      l.expect_size(2, 2, "substeps <n>");
      if (seen_substeps) l.fail("substeps given twice");
      seen_substeps = true;
      m.substeps = l.integer(1, "substeps", 1, 1000);
    } else if (kw == "horizon") {
      l.expect_size(2, 2, "horizon <steps>");
      if (seen_horizon) l.fail("horizon given twice");
      seen_horizon = true;
      m.horizon = static_cast<uint32_t>(l.integer(1, "the horizon", 0, 100000000));
    } else if (kw == "obs") {
      ObsTerm t;
      t.line = l.number();
      if (l.at(1, "a body or 'joint'") == "joint") {
        l.expect_size(5, 6, "obs joint <multibody> <link> pos|vel [name]");
        t.multibody = l.integer(2, "the multibody index", 0, 1000000);
        t.link = l.integer(3, "the link index", 0, 1000000);
        const std::string& q = l.at(4, "pos or vel");
        if (q == "pos")
          t.quantity = Quantity::kJointPos;
        else if (q == "vel")
          t.quantity = Quantity::kJointVel;
        else
          l.fail("expected pos or vel for a joint, got '" + q + "'");
        t.name = tokens.size() == 6
                     ? tokens[5]
                     : lfd_adapter::format("joint:%d:%d.%s", t.multibody, t.link, q.c_str());
      } else if (lfd_adapter::Goals::is_ref(tokens[1])) {
        l.expect_size(2, 3, "obs goal:<name>|const:<name> [field name]");
        t.quantity = Quantity::kGoal;
        t.goal = m.goals.find_ref(tokens[1], l.where());
        t.goal_size = m.goals.size(static_cast<size_t>(t.goal));
        t.name = tokens.size() == 3 ? tokens[2] : tokens[1];
      } else {
        l.expect_size(3, 4, "obs <body> <quantity> [name]");
        t.body = l.body(1);
        parse_quantity(l, tokens[2], &t.quantity, &t.component, true);
        t.name = tokens.size() == 4 ? tokens[3] : tokens[1] + "." + tokens[2];
      }
      for (const ObsTerm& o : m.obs)
        if (o.name == t.name)
          l.fail("the field name '" + t.name + "' is already used on line " +
                 std::to_string(o.line));
      m.obs.push_back(t);
    } else if (kw == "action") {
      ActionTerm a;
      a.line = l.number();
      const std::string& what = l.at(1, "a body, 'hinge' or 'joint'");
      if (what == "hinge") {
        l.expect_size(5, 5, "action hinge <constraint index> <scale> <max impulse>");
        a.kind = ActionKind::kHingeMotor;
        a.constraint = l.integer(2, "the constraint index", 0, 1000000);
        a.scale = l.number(3, "the scale");
        a.max_impulse = l.number(4, "the max impulse");
        if (a.max_impulse <= 0) l.fail("the max impulse must be positive");
      } else if (what == "joint") {
        l.expect_size(5, 5, "action joint <multibody> <link> <scale>");
        a.kind = ActionKind::kJointTorque;
        a.multibody = l.integer(2, "the multibody index", 0, 1000000);
        a.link = l.integer(3, "the link index", 0, 1000000);
        a.scale = l.number(4, "the scale");
      } else {
        l.expect_size(5, 5, "action <body> force|torque|velocity <x|y|z> <scale>");
        a.body = l.body(1);
        const std::string& k = l.at(2, "force, torque or velocity");
        if (k == "force")
          a.kind = ActionKind::kForce;
        else if (k == "torque")
          a.kind = ActionKind::kTorque;
        else if (k == "velocity")
          a.kind = ActionKind::kVelocity;
        else
          l.fail("expected force, torque or velocity, got '" + k + "'");
        a.axis = l.axis(3);
        a.scale = l.number(4, "the scale");
      }
      m.actions.push_back(a);
    } else if (kw == "reward") {
      RewardTerm r;
      r.line = l.number();
      const std::string& k = l.at(1, "alive, distance or ctrl");
      if (k == "alive") {
        l.expect_size(3, 3, "reward alive <value per step>");
        r.kind = RewardKind::kAlive;
        r.weight = l.number(2, "the value");
      } else if (k == "ctrl") {
        l.expect_size(3, 3, "reward ctrl <weight>");
        r.kind = RewardKind::kCtrl;
        r.weight = l.number(2, "the weight");
      } else if (k == "distance") {
        const char* usage = "reward distance <body> <x y z | goal:NAME | const:NAME | body> "
                            "<weight> [axes]";
        l.expect_size(5, 8, usage);
        r.kind = RewardKind::kDistance;
        r.body = l.body(2);
        size_t next = 0;
        r.target = l.target(3, m.goals, &next);
        r.weight = l.number(next, "the weight");
        r.axes = l.axes_at(next + 1);
        check_target(l, r.target, r.axes, m.goals);
      } else {
        l.fail("expected alive, distance or ctrl, got '" + k + "'");
      }
      m.rewards.push_back(r);
    } else if (kw == "terminate") {
      l.expect_size(5, 5, "terminate <body> <quantity.x|y|z> <|> <value>");
      TerminateTerm t;
      t.line = l.number();
      t.body = l.body(1);
      parse_quantity(l, tokens[2], &t.quantity, &t.component, false);
      if (tokens[3] == "<")
        t.below = true;
      else if (tokens[3] == ">")
        t.below = false;
      else
        l.fail("expected < or >, got '" + tokens[3] + "'");
      t.value = l.number(4, "the value");
      m.terminations.push_back(t);
    } else if (kw == "success") {
      l.expect_size(4, 7,
                    "success <body> <x y z | goal:NAME | const:NAME | body> <radius> [axes]");
      SuccessTerm s;
      s.line = l.number();
      s.body = l.body(1);
      size_t next = 0;
      s.target = l.target(2, m.goals, &next);
      s.radius = l.number(next, "the radius");
      if (s.radius <= 0) l.fail("the radius must be positive");
      s.axes = l.axes_at(next + 1);
      check_target(l, s.target, s.axes, m.goals);
      m.successes.push_back(s);
    } else if (kw == "reset_noise") {
      NoiseTerm n;
      n.line = l.number();
      if (l.at(1, "a body or 'joint'") == "joint") {
        l.expect_size(6, 6, "reset_noise joint <multibody> <link> pos|vel <half width>");
        n.multibody = l.integer(2, "the multibody index", 0, 1000000);
        n.link = l.integer(3, "the link index", 0, 1000000);
        const std::string& q = l.at(4, "pos or vel");
        if (q == "pos")
          n.kind = NoiseTerm::kJointPos;
        else if (q == "vel")
          n.kind = NoiseTerm::kJointVel;
        else
          l.fail("expected pos or vel for a joint, got '" + q + "'");
        n.scale = l.number(5, "the half width");
      } else {
        l.expect_size(4, 5, "reset_noise <body> pos|vel|angvel <half width> [axes]");
        n.body = l.body(1);
        const std::string& q = l.at(2, "pos, vel or angvel");
        if (q == "pos")
          n.kind = NoiseTerm::kPos;
        else if (q == "vel")
          n.kind = NoiseTerm::kVel;
        else if (q == "angvel")
          n.kind = NoiseTerm::kAngVel;
        else
          l.fail("expected pos, vel or angvel, got '" + q + "'");
        n.scale = l.number(3, "the half width");
        n.axes = l.axes_at(4);
      }
      if (!(n.scale >= 0 && n.scale <= 100)) l.fail("the half width must be in [0, 100]");
      m.noise.push_back(n);
    } else if (kw == "const" || kw == "goal") {
      m.goals.parse(tokens, l.where());
    } else if (kw == "success_hold") {
      m.hold.parse(tokens, l.where());
    } else {
      l.fail("unknown keyword '" + kw +
             "'; expected timestep, substeps, horizon, obs, action, reward, terminate, success, "
             "success_hold, reset_noise, const or goal");
    }
  }
  if (m.obs.empty()) raise(LFD_E_FORMAT, "mapping: no 'obs' line; at least one is needed");
  if (m.actions.empty()) raise(LFD_E_FORMAT, "mapping: no 'action' line; at least one is needed");
  return m;
}

}  // namespace lfd_bullet
