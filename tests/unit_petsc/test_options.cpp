// Option reading and precedence, component by component (no run):
//  * a variant preset (-scene_base) over its base, and the command line over both;
//  * -pd_G0 typed on the command line replaces the preset's -pd_s0;
//  * -sheet_box with -sheet_edges fixed: the ice grows by one horizon in x and y, and the band is
//    four fixed boxes;
//  * refusals: a -scene_base cycle, a malformed number, a box with 5 numbers (each must return an
//    error, not run on).
#include "../unit/check.hpp"
#include "app/options.hpp"
#include "base/option_read.hpp"
#include "model/material.hpp"

#include <petscsys.h>

#include <cstdlib>
#include <fstream>
#include <string>

using namespace icepd;

static void write(const std::string &path, const std::string &text) {
  std::ofstream(path) << text;
}

static PetscErrorCode load(const std::vector<std::string> &args, std::string &scene) {
  std::vector<char *> argv;
  static std::string prog = "test_options";
  argv.push_back(&prog[0]);
  for (const std::string &a : args)
    argv.push_back(const_cast<char *>(a.c_str()));
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsClear(NULL));
  PetscCall(PetscOptionsInsertArgs(NULL, (int)argv.size(), argv.data())); // what PetscInitialize does with argv
  PetscCall(load_scene_preset(PETSC_COMM_WORLD, (int)argv.size(), argv.data(), scene));
  PetscFunctionReturn(0);
}

static PetscErrorCode run(const std::string &dir) {
  std::string scene;
  PetscFunctionBeginUser;
  write(dir + "/base.opts", "# a base\n-pd_dx 0.05\n-pd_E 4e9\n-pd_s0 0.002\n-region_0_box 0,0,0,1,1,1\n");
  write(dir + "/variant.opts", "-scene_base base\n-pd_dx 0.04\n");
  write(dir + "/loop_a.opts", "-scene_base loop_b\n");
  write(dir + "/loop_b.opts", "-scene_base loop_a\n");
  setenv("ICEPD_OPTIONS_DIR", dir.c_str(), 1);

  PetscCall(load({"-scene", "variant", "-pd_G0", "3"}, scene));
  {
    Material mat;
    IceLattice lat;
    PetscCall(mat.set_from_options(PETSC_COMM_WORLD));
    PetscCall(lat.set_from_options(PETSC_COMM_WORLD));
    check_true("the scene is named after the preset typed", scene == "variant");
    check_close("-pd_dx: the variant's 0.04 over the base's 0.05", lat.dx, 0.04, 0, "exact: read, not computed");
    check_close("-pd_E: the base's, which the variant does not set", mat.E, 4e9, 0, "exact");
    check_true("-pd_G0 typed replaces the preset's -pd_s0 (no 'both given' error)", mat.G0_set && mat.G0 == 3);
    check_true("the base's region is read", lat.regions.size() == 1);
  }
  PetscCall(load({"-scene", "variant", "-pd_dx", "0.03"}, scene));
  {
    IceLattice lat;
    PetscCall(lat.set_from_options(PETSC_COMM_WORLD));
    check_close("-pd_dx typed beats the variant and the base", lat.dx, 0.03, 0, "exact");
  }
  PetscCall(load({"-pd_dx", "0.1", "-pd_horizon_factor", "3", "-sheet_box", "0,0,0,2,1,0.2", "-sheet_edges", "fixed"}, scene));
  {
    IceLattice lat;
    PetscCall(lat.set_from_options(PETSC_COMM_WORLD));
    check_true("no -scene: nothing merged, the scene is 'custom'", scene == "custom");
    const Box b = lat.regions.at(0).box;
    check_close("-sheet_edges fixed: the ice reaches one horizon (0.3 m) below x = 0", b.lo[0], -0.3, 1e-15,
                "3 x 0.1 in floating point");
    check_close("... and beyond y = 1 m", b.hi[1], 1.3, 1e-15, "1 + 3 x 0.1 in floating point");
    check_close("... but not through the thickness", b.hi[2], 0.2, 0, "exact");
    const std::vector<Box> band = lat.clamped_bands();
    check_true("the clamped band is four boxes", band.size() == 4);
    double area = 0; // plan area of the band: the grown sheet less the sheet
    for (const Box &q : band)
      area += (q.hi[0] - q.lo[0]) * (q.hi[1] - q.lo[1]);
    check_close("the band's plan area is (2.6 x 1.6) - (2 x 1) m^2, no overlap", area, 2.6 * 1.6 - 2.0, 1e-12, "floating point");
  }

  // refusals: each returns an error
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
  PetscErrorCode e1 = load({"-scene", "loop_a"}, scene);
  check_true("a -scene_base cycle is refused", e1 != 0);
  PetscErrorCode e2 = load({"-pd_dx", "0.0x2"}, scene);
  if (!e2) {
    IceLattice lat;
    e2 = lat.set_from_options(PETSC_COMM_WORLD);
  }
  check_true("-pd_dx 0.0x2 is refused", e2 != 0);
  PetscErrorCode e3 = load({"-region_0_box", "0,0,0,1,1"}, scene);
  if (!e3) {
    IceLattice lat;
    e3 = lat.set_from_options(PETSC_COMM_WORLD);
  }
  check_true("a box of 5 numbers is refused", e3 != 0);
  PetscCall(PetscPopErrorHandler());
  PetscCall(PetscOptionsClear(NULL));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  char tmpl[] = "/tmp/icepd-opts-XXXXXX";
  const char *dir = mkdtemp(tmpl);
  if (!dir)
    return 1;
  PetscCall(run(dir));
  const int rc = finish("test_options");
  PetscCall(PetscFinalize());
  if (std::system((std::string("rm -rf ") + dir).c_str()))
    std::printf("note: could not remove %s\n", dir);
  return rc;
}
