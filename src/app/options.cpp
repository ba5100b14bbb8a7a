#include "app/options.hpp"

#include "base/option_read.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <map>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace icepd {

std::vector<std::string> available_scenes() {
  std::vector<std::string> names;
  if (DIR *d = opendir(options_dir().c_str())) {
    while (dirent *e = readdir(d)) {
      std::string f = e->d_name;
      if (f.size() > 5 && f.compare(f.size() - 5, 5, ".opts") == 0)
        names.push_back(f.substr(0, f.size() - 5));
    }
    closedir(d);
  }
  std::sort(names.begin(), names.end());
  return names;
}

static std::string join(const std::vector<std::string> &v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i)
    s += (i ? ", " : "") + v[i];
  return s;
}

// The longest option value PETSc's buffers hold whole (PETSC_MAX_PATH_LEN, with its terminator):
// a longer one would be cut before it is checked.
static const size_t kMaxValue = 4096;

static std::string file_problem(const std::string &path, std::vector<std::string> &chain) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0)
    return "cannot read " + path;
  if (S_ISDIR(st.st_mode))
    return path + " is a folder, not a file";
  if (!S_ISREG(st.st_mode))
    return path + " is not a regular file (a device or a pipe cannot be an options file)";
  if (st.st_size > (1 << 20))
    return path + " is larger than 1 MB: not an options file";
  if (std::find(chain.begin(), chain.end(), path) != chain.end() || chain.size() > 8)
    return path + " includes itself through -options_file (or a chain longer than 8)";
  chain.push_back(path);
  std::ifstream in(path);
  if (!in.good())
    return "cannot read " + path;
  std::string line;
  int n = 0, options = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string where = path + ":" + std::to_string(n) + ": ";
    size_t a = line.find_first_not_of(" \t\r");
    if (a == std::string::npos || line[a] == '#' || line.compare(a, 6, "alias ") == 0)
      continue;
    if (!is_option_name(line.c_str() + a))
      return where + "malformed line '" + line + "' (expected '-option [value]' or a # comment)";
    std::istringstream ls(line.substr(0, line.find('#')));
    std::vector<std::string> tok;
    for (std::string t; ls >> t;)
      tok.push_back(t);
    if (tok.size() > 2 || (tok.size() == 2 && is_option_name(tok[1].c_str())))
      return where + "two options on one line ('" + line + "'): one '-option [value]' a line";
    if (tok.size() == 2 && tok[1].size() >= kMaxValue)
      return where + tok[0] + ": a value of " + std::to_string(tok[1].size()) + " characters; allowed: at most " +
             std::to_string(kMaxValue - 1) + " (PETSc's option buffer)";
    if (++options > 500)
      return path + ": more than 500 options in one file (PETSc's options table holds 512)";
    if (tok[0] == "-options_file") {
      if (tok.size() < 2)
        return where + "-options_file without a file";
      const std::string inner = file_problem(tok[1], chain);
      if (!inner.empty())
        return inner;
    }
  }
  chain.pop_back();
  return "";
}

std::string options_file_problem(const std::string &path) {
  std::vector<std::string> chain;
  return file_problem(path, chain);
}

std::string arguments_problem(const std::vector<std::string> &args, const std::string &source) {
  bool after_name = false; // the previous word was an option's name: this one may be its value
  for (size_t k = 0; k < args.size(); ++k) {
    const std::string &t = args[k];
    if (is_option_name(t.c_str())) {
      after_name = true;
      if (t == "-options_file") {
        if (k + 1 >= args.size())
          return "-options_file" + source + ": missing value (a file path)";
        const std::string p = options_file_problem(args[k + 1]);
        if (!p.empty())
          return "-options_file" + source + ": " + p;
      }
      if (t == "-log_view" && k + 1 < args.size() && args[k + 1].size() > 1 && args[k + 1][0] == ':') {
        // PETSc writes the profile at the very end: a folder that is not there fails after the run
        const std::string v = args[k + 1], file = v.substr(1, v.find(':', 1) == std::string::npos ? std::string::npos : v.find(':', 1) - 1);
        const size_t slash = file.rfind('/');
        const std::string dir = slash == std::string::npos ? "." : file.substr(0, std::max<size_t>(slash, 1));
        struct stat st;
        if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || access(dir.c_str(), W_OK) != 0)
          return "-log_view " + v + source + ": its folder " + dir + " is not a writable folder; allowed: a file in one";
      }
      continue;
    }
    if (!after_name)
      return "'" + t + "'" + source + ": a word with no option before it (options start with a dash: -" + t +
             "?); allowed: -option [value] pairs";
    if (t.size() >= kMaxValue)
      return args[k - 1] + source + ": a value of " + std::to_string(t.size()) + " characters; allowed: at most " +
             std::to_string(kMaxValue - 1) + " (PETSc's option buffer)";
    after_name = false;
  }
  return "";
}

// The preset's own base (a line "-scene_base NAME"), or "".
static std::string base_of(const std::string &path) {
  std::ifstream in(path);
  std::string line, base;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string opt, val;
    ls >> opt >> val;
    if (opt == "-scene_base")
      base = val;
  }
  return base;
}

// Path of a scene: a preset NAME in the options folder, or a file path/to/NAME.opts.
static PetscErrorCode scene_path(MPI_Comm comm, const std::string &given, std::string &path, std::string &name) {
  PetscFunctionBeginUser;
  name = given;
  if (given.find('/') != std::string::npos || (given.size() > 5 && given.compare(given.size() - 5, 5, ".opts") == 0)) {
    path = given; // a file of the user's own: -scene path/to/my.opts
    std::string base = given.substr(given.find_last_of('/') == std::string::npos ? 0 : given.find_last_of('/') + 1);
    if (base.size() > 5 && base.compare(base.size() - 5, 5, ".opts") == 0)
      base.resize(base.size() - 5);
    name = base;
  } else {
    const std::vector<std::string> known = available_scenes();
    PetscCheck(std::find(known.begin(), known.end(), given) != known.end(), comm, PETSC_ERR_USER_INPUT,
               "-scene %s: unknown scene; available: %s (presets in %s), or a file path/to/NAME.opts", given.c_str(),
               join(known).c_str(), options_dir().c_str());
    path = options_dir() + "/" + given + ".opts";
  }
  PetscFunctionReturn(0);
}

// Insert a preset after its base (a variant names its base with -scene_base and lists only what
// differs; later values win).
static PetscErrorCode insert_preset(MPI_Comm comm, const std::string &given, std::vector<std::string> &chain) {
  std::string path, name;
  PetscFunctionBeginUser;
  PetscCall(scene_path(comm, given, path, name));
  const std::string problem = options_file_problem(path);
  PetscCheck(problem.empty(), comm, PETSC_ERR_FILE_UNEXPECTED, "-scene %s: %s", chain.empty() ? given.c_str() : chain[0].c_str(),
             problem.c_str());
  PetscCheck(std::find(chain.begin(), chain.end(), name) == chain.end() && chain.size() < 8, comm, PETSC_ERR_USER_INPUT,
             "-scene %s: -scene_base %s makes a cycle or a chain longer than 8 presets", chain[0].c_str(), given.c_str());
  chain.push_back(name);
  const std::string base = base_of(path);
  if (!base.empty())
    PetscCall(insert_preset(comm, base, chain));
  PetscCall(PetscOptionsInsertFile(comm, NULL, path.c_str(), PETSC_TRUE));
  PetscFunctionReturn(0);
}

PetscErrorCode load_scene_preset(MPI_Comm comm, int argc, char **argv, std::string &scene) {
  char name[PETSC_MAX_PATH_LEN] = "";
  PetscBool set;
  PetscFunctionBeginUser;
  record_command_line(argc, argv);
  PetscCall(PetscOptionsGetString(NULL, NULL, "-scene", name, sizeof(name), &set));
  PetscCheck(!set || name[0], comm, PETSC_ERR_USER_INPUT, "-scene: missing value; available scenes: %s",
             join(available_scenes()).c_str());
  if (!set) { // no preset: the scene is what the options say, nothing implicit
    scene = "custom";
    PetscFunctionReturn(0);
  }
  std::vector<std::string> chain;
  std::string path;
  PetscCall(scene_path(comm, name, path, scene));
  PetscCall(insert_preset(comm, name, chain));
  // a structure's shape typed on the command line: the preset's geometry options of that part that
  // only the old shape reads are dropped where the shape changes (they are not the user's, and the
  // new shape would refuse them as unknown); those the new shape reads too (a centre, an axis) stay
  std::vector<std::pair<std::string, std::string>> shapes; // (prefix, the preset's shape)
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a.size() > 12 && a.compare(0, 6, "-body_") == 0 && a.compare(a.size() - 6, 6, "_shape") == 0) {
      char was[64] = "";
      PetscBool had;
      PetscCall(PetscOptionsGetString(NULL, NULL, a.c_str(), was, sizeof(was), &had));
      if (had)
        shapes.push_back({a.substr(0, a.size() - 5), was});
    }
  }
  PetscCall(PetscOptionsInsertArgs(NULL, argc, argv)); // the command line overrides the preset
  for (const auto &ps : shapes) {
    char now[64] = "";
    PetscCall(PetscOptionsGetString(NULL, NULL, (ps.first + "shape").c_str(), now, sizeof(now), NULL));
    if (ps.second == now)
      continue;
    // what each shape reads (model/structure_set.cpp, read_part)
    static const std::map<std::string, std::vector<std::string>> reads = {
        {"cylinder", {"center", "radius", "axis", "length"}}, {"sphere", {"center", "radius"}}, {"box", {"box"}},
        {"halfspace", {"center", "normal"}}, {"suboff", {"center", "axis", "up"}}, {"mesh", {"file", "scale", "center", "axis", "up"}}};
    const auto it = reads.find(now);
    std::string dropped;
    for (const char *g : {"center", "axis", "up", "normal", "radius", "length", "box", "file", "scale"}) {
      if (it != reads.end() && std::find(it->second.begin(), it->second.end(), g) != it->second.end())
        continue; // the new shape reads it too
      const std::string o = ps.first + g;
      PetscBool has;
      PetscCall(PetscOptionsHasName(NULL, NULL, o.c_str(), &has));
      if (has && !on_command_line(o.c_str())) {
        PetscCall(PetscOptionsClearValue(NULL, o.c_str()));
        dropped += (dropped.empty() ? "" : ", ") + o;
      }
    }
    if (!dropped.empty())
      PetscCall(PetscPrintf(comm, "IcePD: %sshape %s replaces the preset's %s; the preset's %s dropped with it\n", ps.first.c_str(),
                            now, ps.second.c_str(), dropped.c_str()));
  }
  // s0 and G0 are two ways to give one number: the one typed on the command line replaces the preset's
  if (on_command_line("-pd_G0") && !on_command_line("-pd_s0"))
    PetscCall(PetscOptionsClearValue(NULL, "-pd_s0"));
  if (on_command_line("-pd_s0") && !on_command_line("-pd_G0"))
    PetscCall(PetscOptionsClearValue(NULL, "-pd_G0"));
  PetscFunctionReturn(0);
}

PetscErrorCode AppOptions::set_from_options(MPI_Comm comm) {
  char buf[PETSC_MAX_PATH_LEN];
  PetscBool set;
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "IcePD: bond-based peridynamics (PMB) for ice broken by rigid structures", NULL);
  const std::string scenes =
      "Scene preset (options/NAME.opts) or a file path/to/NAME.opts; available: " + join(available_scenes());
  note_option("-scene");
  PetscCall(PetscOptionsString("-scene", scenes.c_str(), NULL, scene.c_str(), buf, sizeof(buf), NULL));
  const std::string def_out = "output/" + scene;
  PetscCall(PetscStrncpy(buf, def_out.c_str(), sizeof(buf)));
  note_option("-output_dir");
  PetscCall(PetscOptionsString("-output_dir", "Output folder for energy.csv, load.csv, reactions.csv, probe.csv, fields.h5, ...",
                               NULL, buf, buf, sizeof(buf), &set));
  PetscCheck(!set || buf[0], comm, PETSC_ERR_USER_INPUT, "-output_dir: missing value (a folder path)");
  output_dir = buf;
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

} // namespace icepd
