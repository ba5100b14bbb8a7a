#include "app/ensemble.hpp"

#include "app/checkpoint.hpp"
#include "app/options.hpp"
#include "app/simulation.hpp"
#include "app/summary.hpp"
#include "base/console.hpp"
#include "base/errors.hpp"
#include "base/files.hpp"
#include "base/option_read.hpp"
#include "base/signals.hpp"
#include "metrics/ensemble_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <sys/stat.h>
#include <unistd.h>

namespace icepd {

namespace {

const char *const kVaryNames[] = {"s0", "strength", "perturb"};

struct EnsembleOptions {
  PetscInt size = 0;  // members
  PetscInt ranks = 0; // a member's (0: chosen so every rank is used)
  std::vector<std::string> vary;
  double s0_rel = 1e-4;
  PetscInt seed = 0;
  PetscBool resume = PETSC_FALSE, plot = PETSC_TRUE;
  PetscInt trip_member = -1; // for tests (-test_trip_member, hidden): this member trips a guard at step 20
  // read from the run's own options, before a member's are set
  double s0_factor = 1, scatter = 0, perturb = 0;
  bool varies(const char *what) const { return std::find(vary.begin(), vary.end(), what) != vary.end(); }
  PetscErrorCode set_from_options(MPI_Comm comm);
};

PetscErrorCode EnsembleOptions::set_from_options(MPI_Comm comm) {
  char buf[256] = "";
  PetscBool set;
  PetscMPIInt world;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &world));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-pd_s0_factor", &s0_factor, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-pd_s0_scatter", &scatter, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-pd_lattice_perturb", &perturb, NULL));
  PetscOptionsBegin(comm, NULL, "IcePD ensembles: N members of one scene in one run, and their median and spread", NULL);
  ICEPD_OPT_INT("-ensemble_size", "Members N: the scene run N times, each varied by -ensemble_vary, into OUTPUT/member_k (1)",
                &size, NULL);
  ICEPD_OPT_INT("-ensemble_ranks",
                "Ranks a member (0: the fewest that use every rank with members side by side); must divide the rank count (1)",
                &ranks, NULL);
  PetscCall(check_option_value(comm, "-ensemble_vary", "", OptKind::word));
  note_option("-ensemble_vary");
  PetscCall(PetscOptionsString("-ensemble_vary",
                               "What differs between members, a comma list of: s0 (s0 times 1 + rel k), strength (a new draw of "
                               "-pd_s0_scatter), perturb (a new -pd_lattice_perturb); default s0, and strength with -pd_s0_scatter",
                               NULL, buf, buf, sizeof(buf), &set));
  ICEPD_OPT_REAL("-ensemble_s0_rel", "With -ensemble_vary s0: member k's s0 is s0 (1 + rel k) (1)", &s0_rel, NULL);
  ICEPD_OPT_INT("-ensemble_seed", "Seed of the members' draws (strength, perturb): member k's seed follows from it and k; >= 0",
                &seed, NULL);
  ICEPD_OPT_BOOL("-ensemble_resume",
                 "Resume a stopped ensemble: finished members are kept, stopped ones continue from their checkpoints", &resume, NULL);
  ICEPD_OPT_BOOL("-ensemble_plot", "Draw ensemble.png (postprocess/plot_ensemble.py) when the members end", &plot, NULL);
  PetscOptionsEnd();
  PetscBool help;
  PetscCall(PetscOptionsHasName(NULL, NULL, "-help", &help));
  if (help) // the manual only
    PetscFunctionReturn(0);
  PetscCall(check_option_value(comm, "-test_trip_member", "", OptKind::integer));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-test_trip_member", &trip_member, NULL));
  ICEPD_CHECK_RANGE(size >= 1 && size <= 100000, "-ensemble_size", (double)size, "1 <= N <= 100000");
  PetscCheck(ranks >= 0 && ranks <= world && (ranks == 0 || world % ranks == 0), comm, PETSC_ERR_USER_INPUT,
             "-ensemble_ranks %d: out of range; allowed: 0 (chosen) or a divisor of the %d ranks this run has", (int)ranks, (int)world);
  ICEPD_CHECK_RANGE(s0_rel > 0 && s0_rel * (double)(size - 1) <= 0.5, "-ensemble_s0_rel", s0_rel,
                    "0 < rel and rel (N - 1) <= 0.5 (member N - 1's s0 at most 1.5 times member 0's)");
  ICEPD_CHECK_RANGE(seed >= 0, "-ensemble_seed", (double)seed, ">= 0");
  vary.clear();
  if (!set || !buf[0]) {
    vary.push_back("s0");
    if (scatter > 0)
      vary.push_back("strength");
  } else {
    for (char *w = std::strtok(buf, ","); w; w = std::strtok(nullptr, ",")) {
      bool known = false;
      for (const char *n : kVaryNames)
        known = known || !std::strcmp(w, n);
      PetscCheck(known, comm, PETSC_ERR_USER_INPUT,
                 "-ensemble_vary %s: not offered; allowed: a comma list of s0, strength, perturb (the force sums' order is "
                 "fixed by the lattice sweep: varying it alone is not offered)",
                 w);
      if (!varies(w))
        vary.push_back(w);
    }
  }
  PetscCheck(!varies("strength") || scatter > 0, comm, PETSC_ERR_USER_INPUT,
             "-ensemble_vary strength: needs a scatter to draw anew; allowed with -pd_s0_scatter R (0 < R <= 0.5)");
  PetscCheck(!varies("perturb") || perturb > 0, comm, PETSC_ERR_USER_INPUT,
             "-ensemble_vary perturb: needs a perturbed lattice; allowed with -pd_lattice_perturb P (0 < P <= 0.25)");
  PetscBool has;
  PetscCall(PetscOptionsHasName(NULL, NULL, "-restart", &has));
  PetscCheck(!has, comm, PETSC_ERR_USER_INPUT,
             "-restart with -ensemble_size: each member restarts from its own checkpoint; allowed: -ensemble_resume (the same "
             "command otherwise)");
  PetscCall(PetscOptionsHasName(NULL, NULL, "-checkpoint_file", &has));
  PetscCheck(!has, comm, PETSC_ERR_USER_INPUT,
             "-checkpoint_file with -ensemble_size: each member's checkpoint is OUTPUT/member_k/checkpoint.h5; allowed: no "
             "-checkpoint_file");
  PetscFunctionReturn(0);
}

// A member's seed from the ensemble's and its index (SplitMix64), 0 .. 2^31 - 1.
PetscInt member_seed(PetscInt seed, PetscInt k) {
  uint64_t z = (uint64_t)seed * 0x9e3779b97f4a7c15ull + (uint64_t)k + 1;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return (PetscInt)((z ^ (z >> 31)) & 0x7fffffff);
}

// What makes member k itself, as options ("-name value"): the same on any rank count.
std::vector<std::pair<std::string, std::string>> member_options(const EnsembleOptions &e, PetscInt k) {
  std::vector<std::pair<std::string, std::string>> o;
  char v[64];
  if (e.varies("s0")) {
    std::snprintf(v, sizeof(v), "%.17g", e.s0_factor * (1.0 + e.s0_rel * (double)k));
    o.push_back({"-pd_s0_factor", v});
  }
  if (e.varies("strength"))
    o.push_back({"-pd_s0_scatter_seed", std::to_string((long long)member_seed(e.seed, k))});
  if (e.varies("perturb"))
    o.push_back({"-pd_lattice_perturb_seed", std::to_string((long long)member_seed(e.seed + 1000003, k))});
  return o;
}

bool exists(const std::string &p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

std::string member_dir(const std::string &root, PetscInt k) { return root + "/member_" + std::to_string((long long)k); }

enum Outcome { kNotRun = -1, kDone = 0, kGuard = 1, kStopped = 2, kError = 3 };

// What a finished member ran with: its model options and its end (a resume keeps a member only
// when these are the same now), for member_k/ensemble_member.txt.
std::string member_record_options() {
  std::string s = model_options_text();
  for (const char *o : {"-ts_max_time", "-ts_max_steps"}) {
    char v[256] = "";
    PetscBool set = PETSC_FALSE;
    PetscOptionsGetString(NULL, NULL, o, v, sizeof(v), &set);
    s += std::string(o + 1) + " " + (set ? v : "(not set)") + "\n";
  }
  return s;
}

// member_k/ensemble_member.txt: "outcome: end|guard", "message: ...", then the options.
struct MemberRecord {
  bool have = false;
  Outcome outcome = kNotRun;
  std::string message, options;
};
MemberRecord read_member_record(const std::string &dir) {
  MemberRecord r;
  FILE *f = std::fopen((dir + "/ensemble_member.txt").c_str(), "r");
  if (!f)
    return r;
  std::string text;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof(buf), f)) > 0;)
    text.append(buf, n);
  std::fclose(f);
  const size_t a = text.find('\n'), b = a == std::string::npos ? a : text.find('\n', a + 1);
  if (b == std::string::npos || text.compare(0, 9, "outcome: ") || text.compare(a + 1, 9, "message: "))
    return r;
  r.have = true;
  r.outcome = text.compare(9, a - 9, "end") == 0 ? kDone : kGuard;
  r.message = text.substr(a + 10, b - a - 10);
  r.options = text.substr(b + 1);
  return r;
}
const size_t kMsg = 480; // a member's message, as it travels to rank 0

PetscErrorCode write_whole(const std::string &path, const std::string &text) {
  PetscFunctionBeginUser;
  const std::string part = path + ".partial";
  FILE *f = std::fopen(part.c_str(), "w");
  PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s", part.c_str());
  const bool ok = std::fputs(text.c_str(), f) >= 0;
  PetscCheck(std::fclose(f) == 0 && ok, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot write %s", part.c_str());
  PetscCheck(std::rename(part.c_str(), path.c_str()) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot rename %s", part.c_str());
  PetscFunctionReturn(0);
}

// Member k on this rank's group: its options set, run whole, the outcome and its message.
PetscErrorCode run_member(MPI_Comm sub, const EnsembleOptions &e, const std::string &root, const std::string &scene, PetscInt k,
                          Outcome *out, std::string *msg) {
  PetscFunctionBeginUser;
  const std::string dir = member_dir(root, k);
  *out = kNotRun;
  msg->clear();
  bool restart = false;
  if (e.resume) {
    const MemberRecord rec = read_member_record(dir);
    if (rec.have) { // finished before (ensemble_run checked it ran with these options): kept as it is
      *out = rec.outcome;
      *msg = rec.message;
      PetscFunctionReturn(0);
    }
    restart = exists(dir + "/checkpoint.h5");
  }
  PetscCall(PetscOptionsSetValue(NULL, "-output_dir", dir.c_str()));
  for (const auto &kv : member_options(e, k))
    PetscCall(PetscOptionsSetValue(NULL, kv.first.c_str(), kv.second.c_str()));
  if (restart)
    PetscCall(PetscOptionsSetValue(NULL, "-restart", (dir + "/checkpoint.h5").c_str()));
  else
    PetscCall(PetscOptionsClearValue(NULL, "-restart"));
  if (k == e.trip_member)
    PetscCall(PetscOptionsSetValue(NULL, "-test_trip_step", "20"));
  else
    PetscCall(PetscOptionsClearValue(NULL, "-test_trip_step"));
  int subrank;
  PetscCallMPI(MPI_Comm_rank(sub, &subrank));
  if (subrank == 0) // this member runs again: its record of an earlier finish goes
    std::remove((dir + "/ensemble_member.txt").c_str());
  console_prefix("[member " + std::to_string((long long)k) + "] ");
  forget_error();
  PetscErrorCode ierr;
  {
    Simulation s;
    s.member = true;
    s.opt.scene = scene; // the preset's name, as a single run records it in summary.json
    s.model.comm = sub;
    ierr = sim_setup(s);
    if (!ierr)
      ierr = sim_run(s);
    const PetscErrorCode d = sim_destroy(s);
    if (!ierr)
      ierr = d;
    if (!ierr) {
      *out = s.interrupted ? kStopped : s.model.stopped().empty() ? kDone : kGuard;
      *msg = s.model.stopped();
    }
  }
  console_prefix("");
  if (ierr) {
    *out = kError;
    *msg = recorded_error();
  }
  if ((*out == kDone || *out == kGuard) && subrank == 0) // the member's own record, for a resume
    PetscCall(write_whole(dir + "/ensemble_member.txt", std::string("outcome: ") + (*out == kDone ? "end" : "guard") + "\nmessage: " +
                                                           *msg + "\n" + member_record_options()));
  PetscFunctionReturn(0);
}

// ---- the aggregate (rank 0 of the world, after every member) ----

std::string num(double x) {
  if (!std::isfinite(x))
    return "null";
  char b[40];
  std::snprintf(b, sizeof(b), "%.9g", x);
  return b;
}

struct Aggregate {
  std::string json, csv, headline; // headline: the main load's peak as median [min-max] (n)
};

// The load columns (every column of load.csv but step and time) at the first finished member's
// times: per column median, quartiles, min and max over the members that reach that time.
std::string aggregate_loads(const std::string &root, const std::vector<PetscInt> &done) {
  std::vector<Table> tabs;
  for (PetscInt k : done) {
    Table t;
    if (read_table(member_dir(root, k) + "/load.csv", t).empty() && t.column("time_s") >= 0)
      tabs.push_back(t);
  }
  if (tabs.empty())
    return "";
  const Table &t0 = tabs[0];
  const int tc = t0.column("time_s");
  const std::vector<double> &at = t0.cols[tc];
  std::vector<std::string> cols;
  for (const std::string &n : t0.names)
    if (n != "step" && n != "time_s")
      cols.push_back(n);
  std::vector<std::vector<std::vector<double>>> vals(cols.size()); // column, member, time
  for (size_t c = 0; c < cols.size(); ++c)
    for (const Table &t : tabs) {
      const int ci = t.column(cols[c]), ti = t.column("time_s");
      vals[c].push_back(ci >= 0 ? resample(t, ti, ci, at) : std::vector<double>(at.size(), NAN));
    }
  std::string s = "time_s,members";
  for (const std::string &c : cols)
    s += "," + c + "_median," + c + "_q1," + c + "_q3," + c + "_min," + c + "_max";
  s += "\n";
  char b[64];
  for (size_t i = 0; i < at.size(); ++i) {
    std::snprintf(b, sizeof(b), "%.9e", at[i]);
    s += b;
    size_t members = 0;
    for (const auto &m : vals.empty() ? std::vector<std::vector<double>>() : vals[0])
      members += std::isfinite(m[i]);
    s += "," + std::to_string(members);
    for (size_t c = 0; c < cols.size(); ++c) {
      std::vector<double> v;
      for (const auto &m : vals[c])
        if (std::isfinite(m[i]))
          v.push_back(m[i]);
      const Spread sp = spread_of(v);
      for (double x : {sp.median, sp.q1, sp.q3, sp.min, sp.max}) {
        std::snprintf(b, sizeof(b), ",%.9e", v.empty() ? NAN : x);
        s += b;
      }
    }
    s += "\n";
  }
  return s;
}

Aggregate aggregate(const EnsembleOptions &e, const std::string &root, const std::string &scene, const std::vector<int> &outcome,
                    const std::vector<std::string> &msg, int groups, int ranks, double wall) {
  Aggregate a;
  std::vector<PetscInt> done;
  for (PetscInt k = 0; k < e.size; ++k)
    if (outcome[k] == kDone)
      done.push_back(k);
  // every numeric summary key, in the first finished member's order; per member its value
  std::vector<std::string> keys;
  std::map<std::string, std::vector<double>> by_member; // NaN: not there; -inf: never happened
  std::set<std::string> seen;
  for (PetscInt k : done)
    for (const SummaryEntry &en : read_summary(member_dir(root, k) + "/summary.txt")) {
      if (en.kind == SummaryEntry::text)
        continue;
      if (!seen.count(en.key))
        seen.insert(en.key), keys.push_back(en.key), by_member[en.key].assign(e.size, NAN);
      by_member[en.key][k] = en.kind == SummaryEntry::never ? -HUGE_VAL : en.x;
    }
  std::string j = "{\n  \"scene\": " + json_string(scene) + ",\n  \"members\": " + std::to_string((long long)e.size) +
                  ",\n  \"finished\": " + std::to_string(done.size()) + ",\n  \"vary\": [";
  for (size_t v = 0; v < e.vary.size(); ++v)
    j += (v ? ", " : "") + json_string(e.vary[v]);
  j += "],\n  \"s0_rel\": " + num(e.s0_rel) + ",\n  \"seed\": " + std::to_string((long long)e.seed) +
       ",\n  \"ranks_per_member\": " + std::to_string(ranks) + ",\n  \"side_by_side\": " + std::to_string(groups) +
       ",\n  \"wall_s\": " + num(wall) + ",\n  \"quantiles\": \"linear between order statistics (numpy's default)\",\n";
  j += "  \"member_runs\": [\n";
  for (PetscInt k = 0; k < e.size; ++k) {
    std::string opts;
    for (const auto &kv : member_options(e, k))
      opts += (opts.empty() ? "" : " ") + kv.first + " " + kv.second;
    const std::string o = outcome[k] == kDone ? "end" : outcome[k] == kGuard ? msg[k].substr(0, msg[k].find(" tripped")) : "not run";
    j += "    {\"member\": " + std::to_string((long long)k) + ", \"folder\": " + json_string("member_" + std::to_string((long long)k)) +
         ", \"options\": " + json_string(opts) + ", \"ended_by\": " + json_string(o) +
         (outcome[k] == kGuard ? ", \"message\": " + json_string(msg[k]) : std::string()) + "}" + (k + 1 < e.size ? ",\n" : "\n");
  }
  j += "  ],\n  \"metrics\": {\n";
  for (size_t q = 0; q < keys.size(); ++q) {
    const std::vector<double> &v = by_member[keys[q]];
    std::vector<double> x;
    size_t never = 0;
    for (PetscInt k : done) {
      if (std::isfinite(v[k]))
        x.push_back(v[k]);
      else if (v[k] == -HUGE_VAL)
        ++never;
    }
    const Spread sp = spread_of(x);
    j += "    " + json_string(keys[q]) + ": {\"n\": " + std::to_string(sp.n);
    if (never)
      j += ", \"never\": " + std::to_string(never);
    j += ", \"median\": " + num(sp.n ? sp.median : NAN) + ", \"q1\": " + num(sp.n ? sp.q1 : NAN) + ", \"q3\": " +
         num(sp.n ? sp.q3 : NAN) + ", \"min\": " + num(sp.n ? sp.min : NAN) + ", \"max\": " + num(sp.n ? sp.max : NAN) +
         ", \"values\": [";
    for (PetscInt k = 0; k < e.size; ++k)
      j += (k ? ", " : "") + num(v[k]);
    j += "]}" + std::string(q + 1 < keys.size() ? ",\n" : "\n");
  }
  j += "  }\n}\n";
  a.json = j;
  a.csv = aggregate_loads(root, done);
  // the headline: the largest peak among the bodies' and supports' (*_peak_N)
  std::string best;
  double best_med = -1;
  for (const std::string &k : keys)
    if (k.size() > 7 && !k.compare(k.size() - 7, 7, "_peak_N")) {
      std::vector<double> x;
      for (PetscInt m : done)
        if (std::isfinite(by_member[k][m]))
          x.push_back(by_member[k][m]);
      const Spread sp = spread_of(x);
      if (sp.n && std::fabs(sp.median) > best_med) {
        best_med = std::fabs(sp.median);
        char b[200];
        std::snprintf(b, sizeof(b), "%s median %.4g [%.4g - %.4g] (n = %zu)", k.c_str(), sp.median, sp.min, sp.max, sp.n);
        best = b;
      }
    }
  a.headline = best;
  return a;
}

} // namespace

PetscErrorCode ensemble_help(MPI_Comm comm) {
  EnsembleOptions e;
  PetscFunctionBeginUser;
  PetscCall(e.set_from_options(comm));
  PetscFunctionReturn(0);
}

PetscErrorCode ensemble_requested(bool *yes) {
  PetscBool has;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(NULL, NULL, "-ensemble_size", &has));
  *yes = has;
  PetscFunctionReturn(0);
}

PetscErrorCode ensemble_run(const std::vector<std::string> &args, const std::string &scene, int *exit_code) {
  const MPI_Comm world = PETSC_COMM_WORLD;
  EnsembleOptions e;
  AppOptions app;
  PetscMPIInt rank, size;
  PetscLogDouble t0, t1;
  PetscFunctionBeginUser;
  *exit_code = 1;
  PetscCall(PetscTime(&t0));
  PetscCallMPI(MPI_Comm_rank(world, &rank));
  PetscCallMPI(MPI_Comm_size(world, &size));
  app.scene = scene;
  PetscCall(app.set_from_options(world));
  PetscCall(e.set_from_options(world));
  const std::string root = app.output_dir;
  if (e.resume) // a finished member is kept only if it ran with this command's options (its own s0 factor, ...)
    for (PetscInt k = 0; k < e.size; ++k) {
      const MemberRecord rec = read_member_record(member_dir(root, k));
      if (!rec.have)
        continue;
      for (const auto &kv : member_options(e, k))
        PetscCall(PetscOptionsSetValue(NULL, kv.first.c_str(), kv.second.c_str()));
      const std::string now = member_record_options();
      if (rec.options != now) {
        std::string first; // the first line that differs
        size_t i = 0;
        while (i < now.size() && i < rec.options.size() && now[i] == rec.options[i])
          ++i;
        const size_t l0 = rec.options.rfind('\n', i ? i - 1 : 0);
        const size_t from = i == 0 || l0 == std::string::npos ? 0 : l0 + 1;
        first = rec.options.substr(from, rec.options.find('\n', from) - from);
        SETERRQ(world, PETSC_ERR_USER_INPUT,
                "-ensemble_resume: %s finished with other options (its '%s' differs from this command's); allowed: the "
                "command that started the ensemble, or a new ensemble without -ensemble_resume",
                member_dir(root, k).c_str(), first.c_str());
      }
    }
  // groups of R ranks: R chosen as the fewest ranks that still use every rank (the most groups
  // that divide the rank count, at most one a member)
  int R = (int)e.ranks;
  if (R == 0) {
    int G = 1;
    for (int g = 1; g <= size; ++g)
      if (size % g == 0 && g <= e.size)
        G = g;
    R = size / G;
  }
  const int groups = size / R, group = rank / R;
  MPI_Comm sub;
  PetscCallMPI(MPI_Comm_split(world, group, rank, &sub));
  PetscMPIInt subrank;
  PetscCallMPI(MPI_Comm_rank(sub, &subrank));
  std::string vary;
  for (const std::string &v : e.vary)
    vary += (vary.empty() ? "" : ",") + v;
  const std::string layout = groups > 1 ? std::to_string(groups) + " side by side on " + std::to_string(R) + " rank(s) each"
                                          : "one at a time on " + std::to_string(R) + " rank(s)";
  PetscCall(PetscPrintf(world, "IcePD ensemble: %d members of %s varying %s, %s; members in %s/member_k\n", (int)e.size,
                        scene.c_str(), vary.c_str(), layout.c_str(), root.c_str()));

  std::vector<int> outcome(e.size, kNotRun);
  std::vector<char> msgs((size_t)e.size * kMsg, 0);
  bool group_error = false;
  for (PetscInt k = group; k < e.size; k += groups) {
    int stop = stop_signal();
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &stop, 1, MPI_INT, MPI_MAX, sub)); // every rank of the group alike
    if (stop || group_error)
      break;
    Outcome o;
    std::string m;
    PetscCall(run_member(sub, e, root, scene, k, &o, &m));
    if (subrank == 0) {
      outcome[k] = o;
      std::strncpy(msgs.data() + (size_t)k * kMsg, m.c_str(), kMsg - 1);
    }
    if (o == kError || o == kStopped)
      group_error = group_error || o == kError;
    if (o == kStopped)
      break;
  }
  PetscCallMPI(MPI_Comm_free(&sub));
  // every member's outcome and message to every rank (only its group's rank 0 gave one)
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, outcome.data(), (int)e.size, MPI_INT, MPI_MAX, world));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, msgs.data(), (int)msgs.size(), MPI_UNSIGNED_CHAR, MPI_BOR, world));
  std::vector<std::string> msg(e.size);
  for (PetscInt k = 0; k < e.size; ++k)
    msg[k] = std::string(msgs.data() + (size_t)k * kMsg);
  PetscCall(PetscTime(&t1));

  // an error: one line per distinct message, naming its members; no aggregate
  std::vector<std::pair<std::string, std::string>> errors; // message, members
  for (PetscInt k = 0; k < e.size; ++k)
    if (outcome[k] == kError) {
      auto it = std::find_if(errors.begin(), errors.end(), [&](const auto &p) { return p.first == msg[k]; });
      if (it == errors.end())
        errors.push_back({msg[k], std::to_string((long long)k)});
      else
        it->second += ", " + std::to_string((long long)k);
    }
  if (!errors.empty()) {
    if (rank == 0)
      for (const auto &p : errors)
        std::fprintf(stderr, "icepd: error: %s%s%s\n", e.size > 1 ? (p.second.find(',') != std::string::npos ? "members " : "member ") : "",
                     e.size > 1 ? (p.second + ": ").c_str() : "", p.first.c_str());
    std::fflush(stderr);
    *exit_code = 1;
    PetscFunctionReturn(0);
  }
  bool ran = false, complete = true;
  for (PetscInt k = 0; k < e.size; ++k) {
    ran = ran || outcome[k] != kNotRun;
    complete = complete && (outcome[k] == kDone || outcome[k] == kGuard);
  }
  if (rank == 0 && ran) // an earlier aggregate must not sit beside these members
    for (const char *f : {"ensemble.json", "ensemble.csv", "ensemble.png"})
      std::remove((root + "/" + f).c_str());
  if (!complete) { // a signal: the members so far are kept; the same command with -ensemble_resume goes on
    std::string cmd;
    for (size_t k = 0; k < args.size(); ++k) {
      if (args[k] == "-test_stop_step" || args[k] == "-ensemble_resume") {
        k += k + 1 < args.size() && !is_option_name(args[k + 1].c_str());
        continue;
      }
      cmd += (cmd.empty() ? "" : " ") + args[k];
    }
    cmd += " -ensemble_resume";
    if (size > 1)
      cmd = "mpiexec -n " + std::to_string(size) + " " + cmd;
    std::string left;
    for (PetscInt k = 0; k < e.size; ++k)
      if (outcome[k] != kDone && outcome[k] != kGuard)
        left += (left.empty() ? "" : ", ") + std::to_string((long long)k);
    PetscCall(PetscPrintf(world, "IcePD ensemble stopped by a signal: members %s not finished (each stopped one has its checkpoint). "
                                 "Resume with (on the same rank count, or any other):\n  %s\n",
                          left.c_str(), cmd.c_str()));
    *exit_code = kExitInterrupted;
    PetscFunctionReturn(0);
  }
  // the aggregate
  int guards = 0;
  for (PetscInt k = 0; k < e.size; ++k)
    if (outcome[k] == kGuard) {
      ++guards;
      PetscCall(PetscPrintf(world, "IcePD ensemble: member %d stopped by a guard and is left out of the aggregate: %s\n", (int)k,
                            msg[k].c_str()));
    }
  if (rank == 0) {
    const Aggregate a = aggregate(e, root, scene, outcome, msg, groups, R, t1 - t0);
    PetscCall(write_whole(root + "/ensemble.json", a.json));
    if (!a.csv.empty())
      PetscCall(write_whole(root + "/ensemble.csv", a.csv));
    std::string plot = "not drawn (-ensemble_plot 0)";
    if (e.plot) {
      const std::string cmd = std::string("'") + ICEPD_POSTPROCESS_DIR + "/plot_ensemble.py' '" + root + "' > '" + root +
                              "/plot_ensemble.log' 2>&1";
      plot = std::system(cmd.c_str()) == 0 ? "ensemble.png" : "ensemble.png not drawn (see plot_ensemble.log)";
    }
    std::printf("IcePD ensemble done: %d of %d members finished in %.1f s wall; %s; ensemble.json, ensemble.csv, %s in %s\n",
                (int)(e.size - guards), (int)e.size, t1 - t0, a.headline.c_str(), plot.c_str(), root.c_str());
    std::fflush(stdout);
  }
  *exit_code = guards ? kExitMemberStopped : 0;
  PetscFunctionReturn(0);
}

} // namespace icepd
