// The application's own options (-scene, -output_dir) and the scene presets: a preset is a file
// of options (options/NAME.opts), optionally a variant of a base preset (a line -scene_base NAME),
// merged under the command line (the command line wins).  Every other option belongs to the
// component that reads it (model/, monitors/).
#pragma once
#include "base/files.hpp"

#include <petscsys.h>

#include <string>
#include <vector>

namespace icepd {

struct AppOptions {
  std::string scene = "custom"; // the preset's name; "custom" when the options alone make the scene
  std::string output_dir;       // default output/SCENE
  PetscErrorCode set_from_options(MPI_Comm comm);
};

// -scene NAME: insert options/NAME.opts (after its -scene_base, if any), or -scene path/to/FILE.opts,
// under the command line (the command line wins; -pd_G0 typed there replaces a preset's -pd_s0 and
// the other way round).  Without -scene nothing is merged: the scene is what the options say.
PetscErrorCode load_scene_preset(MPI_Comm comm, int argc, char **argv, std::string &scene);

// "" when an options file is lines of "-option [value]" and # comments, else what is wrong (file:line).
std::string options_file_problem(const std::string &path);
// "" when a list of words (the command line, or PETSC_OPTIONS split at blanks; source names it
// in the message, e.g. " in PETSC_OPTIONS") is -option [value] pairs with every -options_file
// readable, else what is wrong: a stray word (an option's value is one word), a value longer than
// PETSc's buffers hold, a bad options file.
std::string arguments_problem(const std::vector<std::string> &args, const std::string &source);

// Names of the scene presets found in the options folder.
std::vector<std::string> available_scenes(); // options_dir() is in base/files.hpp

} // namespace icepd
