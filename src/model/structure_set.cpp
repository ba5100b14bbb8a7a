#include "model/structure_set.hpp"

#include "base/files.hpp"
#include "base/option_read.hpp"
#include "structures/mesh_shape.hpp"
#include "structures/suboff.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace icepd {

const char *const kShapeTypeNames[] = {"cylinder", "sphere", "box", "halfspace", "suboff", "mesh", "ShapeType", "SHAPE_", nullptr};

// A body frame from an axis and an up direction (SUBOFF, meshes): both non-zero, not parallel.
static PetscErrorCode check_frame(MPI_Comm comm, const PartSpec &p, const std::string &ax, const std::string &up) {
  PetscFunctionBeginUser;
  const Vec3 a(p.axis[0], p.axis[1], p.axis[2]), u(p.up[0], p.up[1], p.up[2]);
  PetscCheck(a.norm() > 0 && a.cross(u).norm() > 1e-6 * a.norm() * u.norm(), comm, PETSC_ERR_USER_INPUT,
             "%s, %s: the axis must be non-zero and the up direction not parallel to it", ax.c_str(), up.c_str());
  PetscFunctionReturn(0);
}

// The rotation whose rows are the body axes x, y, z in world coordinates (x along axis, z towards up).
static Eigen::Matrix3d body_axes(const PartSpec &p) {
  const Vec3 ex = Vec3(p.axis[0], p.axis[1], p.axis[2]).normalized(), u(p.up[0], p.up[1], p.up[2]);
  const Vec3 ez = (u - u.dot(ex) * ex).normalized(), ey = ez.cross(ex);
  Eigen::Matrix3d R;
  R.row(0) = ex, R.row(1) = ey, R.row(2) = ez;
  return R;
}

// One part of a structure; prefix is "-body_N_" or "-body_N_part_K_".  *set: it exists.  Under
// -help (help_listing) every shape's options are read in turn, nothing required or checked.
static PetscErrorCode read_part(PetscOptionItems *PetscOptionsObject, MPI_Comm comm, const std::string &pre, PartSpec &p,
                                PetscBool *set) {
  PetscBool has;
  PetscFunctionBeginUser;
  const std::string shape = pre + "shape";
  PetscCall(check_option_value(comm, shape.c_str(), "", OptKind::word));
  PetscCall(PetscOptionsEnum(shape.c_str(), "Structure shape (choose one of the list)", NULL, kShapeTypeNames, (PetscEnum)p.type,
                             (PetscEnum *)&p.type, set));
  const bool help = help_listing();
  if (!*set && !help)
    PetscFunctionReturn(0);
  *set = PETSC_TRUE;
  auto need = [&](const std::string &name, const char *what) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCheck(help || has, comm, PETSC_ERR_USER_INPUT, "%s %s needs %s (%s)", shape.c_str(), kShapeTypeNames[(int)p.type], name.c_str(),
               what);
    PetscFunctionReturn(0);
  };
  const std::string c = pre + "center", r = pre + "radius", l = pre + "length", ax = pre + "axis", nm = pre + "normal",
                    bx = pre + "box", up = pre + "up";
  const ShapeType given = p.type;
  for (int ti = 0; ti < (help ? (int)ShapeType::mesh + 1 : 1); ++ti) {
  if (help)
    p.type = (ShapeType)ti;
  switch (p.type) {
  case ShapeType::cylinder:
  case ShapeType::sphere:
    PetscCall(read_vec3_option(PetscOptionsObject, comm, c.c_str(), "Centre x,y,z (m)", p.center, &has));
    PetscCall(need(c, "x,y,z in m"));
    PetscCall(check_option_value(comm, r.c_str(), "radius (m)", OptKind::real));
    PetscCall(PetscOptionsReal(r.c_str(), "Radius (m)", NULL, p.radius, &p.radius, &has));
    PetscCall(need(r, "m"));
    PetscCheck(help || p.radius > 0, comm, PETSC_ERR_USER_INPUT, "%s %s: out of range; allowed: > 0 m", r.c_str(),
               fmt_num(p.radius).c_str());
    if (p.type == ShapeType::sphere)
      break;
    PetscCall(read_vec3_option(PetscOptionsObject, comm, ax.c_str(), "Cylinder axis direction x,y,z (1)", p.axis, &has));
    PetscCall(need(ax, "a direction x,y,z"));
    PetscCheck(help || std::fabs(p.axis[0]) + std::fabs(p.axis[1]) + std::fabs(p.axis[2]) > 0, comm, PETSC_ERR_USER_INPUT,
               "%s: the axis must not be zero", ax.c_str());
    PetscCall(check_option_value(comm, l.c_str(), "length (m)", OptKind::real));
    PetscCall(PetscOptionsReal(l.c_str(), "Cylinder length along its axis (m)", NULL, p.length, &p.length, &has));
    PetscCall(need(l, "m"));
    PetscCheck(help || p.length > 0, comm, PETSC_ERR_USER_INPUT, "%s %s: out of range; allowed: > 0 m", l.c_str(),
               fmt_num(p.length).c_str());
    break;
  case ShapeType::box:
    PetscCall(read_box_option(PetscOptionsObject, comm, bx.c_str(), "Box xmin,ymin,zmin,xmax,ymax,zmax (m)", p.box, &has));
    PetscCall(need(bx, "xmin,ymin,zmin,xmax,ymax,zmax in m"));
    break;
  case ShapeType::suboff: // DARPA SUBOFF model scale (docs/suboff_geometry.md)
    PetscCall(read_vec3_option(PetscOptionsObject, comm, c.c_str(), "SUBOFF: position of the bow tip x,y,z (m)", p.center, &has));
    PetscCall(need(c, "the bow tip x,y,z in m"));
    p.axis[0] = 1, p.axis[1] = 0, p.axis[2] = 0;
    PetscCall(
        read_vec3_option(PetscOptionsObject, comm, ax.c_str(), "SUBOFF: hull axis from bow to stern x,y,z (1)", p.axis, &has));
    PetscCall(read_vec3_option(PetscOptionsObject, comm, up.c_str(), "SUBOFF: direction of the sail x,y,z (1)", p.up, &has));
    if (!help)
      PetscCall(check_frame(comm, p, ax, up));
    break;
  case ShapeType::mesh: {
    const std::string fl = pre + "file", sc = pre + "scale";
    char path[PETSC_MAX_PATH_LEN] = "";
    note_option(fl.c_str());
    PetscCall(PetscOptionsString(fl.c_str(), "Mesh: a closed triangle mesh, .stl (binary or ASCII) or .obj (a path, or a file "
                                 "beside the scene presets)", NULL, path, path, sizeof(path), &has));
    PetscCall(need(fl, "a .stl or .obj file"));
    PetscCall(check_option_value(comm, sc.c_str(), "metres per file unit (1)", OptKind::real));
    PetscCall(PetscOptionsReal(sc.c_str(), "Mesh: metres per unit of the file (0.001 for millimetres) (m)", NULL, p.scale, &p.scale,
                               NULL));
    PetscCheck(help || (p.scale > 0 && p.scale <= 1e6), comm, PETSC_ERR_USER_INPUT, "%s %s: out of range; allowed: 0 < scale <= 1e6 m a unit",
               sc.c_str(), fmt_num(p.scale).c_str());
    PetscCall(read_vec3_option(PetscOptionsObject, comm, c.c_str(), "Mesh: where the file's origin goes x,y,z (m)", p.center, &has));
    p.axis[0] = 1, p.axis[1] = 0, p.axis[2] = 0;
    PetscCall(read_vec3_option(PetscOptionsObject, comm, ax.c_str(), "Mesh: the direction of the file's x axis x,y,z (1)", p.axis,
                               &has));
    PetscCall(read_vec3_option(PetscOptionsObject, comm, up.c_str(),
                               "Mesh: the direction of the file's z axis x,y,z (1; made normal to the x axis)", p.up, &has));
    if (help)
      break; // the manual: no file to read
    p.file = path;
    const std::string found = find_data_file(p.file);
    PetscCheck(!found.empty(), comm, PETSC_ERR_USER_INPUT, "%s %s: no such file (here or in %s)", fl.c_str(), path,
               options_dir().c_str());
    PetscCall(check_frame(comm, p, ax, up));
    TriMesh m;
    std::string err = read_mesh(found, m);
    PetscCheck(err.empty(), comm, PETSC_ERR_USER_INPUT, "%s %s: %s", fl.c_str(), found.c_str(), err.c_str());
    auto shells = std::make_shared<std::vector<TriMesh>>();
    err = check_closed_solid(m, shells.get());
    for (size_t k = 0; k < shells->size() && err.empty(); ++k)
      err = shell_self_intersection((*shells)[k]);
    PetscCheck(err.empty(), comm, PETSC_ERR_USER_INPUT, "%s %s: %s", fl.c_str(), found.c_str(), err.c_str());
    for (TriMesh &s : *shells)
      for (Vec3 &v : s.v)
        v *= p.scale;
    {
      size_t nt = 0;
      double vol = 0;
      Vec3 lo = Vec3::Constant(HUGE_VAL), hi = -lo, l, h;
      for (const TriMesh &s : *shells)
        nt += s.f.size(), vol += s.volume(), s.bounds(l, h), lo = lo.cwiseMin(l), hi = hi.cwiseMax(h);
      PetscCall(PetscPrintf(comm,
                            "IcePD %s %s: %zu triangles in %zu closed shell(s), %.6g m^3 (the shells' sum), %.4g x %.4g x %.4g m\n",
                            fl.c_str(), found.c_str(), nt, shells->size(), vol, hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]));
    }
    p.shells = shells;
    p.file = found;
    break;
  }
  case ShapeType::halfspace:
    PetscCall(read_vec3_option(PetscOptionsObject, comm, c.c_str(), "A point on the plane x,y,z (m)", p.center, &has));
    PetscCall(need(c, "a point on the plane, x,y,z in m"));
    PetscCall(
        read_vec3_option(PetscOptionsObject, comm, nm.c_str(), "Outward normal of the half-space x,y,z (1)", p.normal, &has));
    PetscCall(need(nm, "the outward normal x,y,z"));
    PetscCheck(help || std::fabs(p.normal[0]) + std::fabs(p.normal[1]) + std::fabs(p.normal[2]) > 0, comm, PETSC_ERR_USER_INPUT,
               "%s: the normal must not be zero", nm.c_str());
    break;
  }
  }
  p.type = given;
  PetscFunctionReturn(0);
}

PetscErrorCode StructureSet::set_from_options(MPI_Comm comm) {
  PetscBool set;
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "IcePD structures: rigid bodies and their contact with the ice", NULL);
  // Rigid structures: -body_N_* is part 0 of structure N, -body_N_part_K_* further parts (their union)
  for (int b = 0; b < kMaxNumbered; ++b) {
    BodySpec body;
    char pre[64];
    PetscCall(PetscSNPrintf(pre, sizeof(pre), "-body_%d_", b));
    for (int k = 0; k < kMaxNumbered; ++k) {
      char ppre[96];
      if (k == 0)
        PetscCall(PetscStrncpy(ppre, pre, sizeof(ppre)));
      else
        PetscCall(PetscSNPrintf(ppre, sizeof(ppre), "-body_%d_part_%d_", b, k));
      PartSpec part;
      PetscCall(read_part(PetscOptionsObject, comm, ppre, part, &set));
      if (!set)
        break;
      body.parts.push_back(part);
      if (help_listing()) // the manual: -body_N_part_K_* takes a part's options as -body_N_*
        break;
    }
    if (body.parts.empty())
      break;
    const std::string vname = std::string(pre) + "velocity", fname = std::string(pre) + "friction";
    PetscReal hist[4 * 64] = {0, 0, 0};
    PetscInt nh = 4 * 64;
    PetscBool hset;
    PetscCall(
        check_option_value(comm, vname.c_str(), "vx,vy,vz or t0,vx0,vy0,vz0,t1,... (m/s, s)", OptKind::real_list, -1, 4 * 64));
    PetscCall(PetscOptionsRealArray(
        vname.c_str(), "Velocity: constant vx,vy,vz (m/s), or a history t0,vx0,vy0,vz0,t1,... (s, m/s), linear between its times and "
        "constant before the first and after the last (a ramp from rest: 0,0,0,0,t1,vx,vy,vz)", NULL,
        hist, &nh, &hset));
    if (!hset || nh == 3) {
      body.t.push_back(0);
      body.v.push_back({hist[0], hist[1], hist[2]});
    } else {
      PetscCheck(nh >= 4 && nh % 4 == 0, comm, PETSC_ERR_USER_INPUT,
                 "%s: expected vx,vy,vz or groups of 4 numbers t,vx,vy,vz (s, m/s), got %d numbers", vname.c_str(), (int)nh);
      for (int k = 0; k < nh / 4; ++k) {
        PetscCheck(k == 0 || hist[4 * k] > hist[4 * k - 4], comm, PETSC_ERR_USER_INPUT, "%s: times must increase (%s after %s)",
                   vname.c_str(), fmt_num(hist[4 * k]).c_str(), fmt_num(hist[4 * k - 4]).c_str());
        body.t.push_back(hist[4 * k]);
        body.v.push_back({hist[4 * k + 1], hist[4 * k + 2], hist[4 * k + 3]});
      }
    }
    PetscCall(check_option_value(comm, fname.c_str(), "Coulomb coefficient (1)", OptKind::real));
    PetscCall(PetscOptionsReal(fname.c_str(), "Coulomb friction coefficient between ice and structure (1)", NULL, body.friction,
                               &body.friction, NULL));
    PetscCheck(body.friction >= 0, comm, PETSC_ERR_USER_INPUT, "%s %s: out of range; allowed: >= 0", fname.c_str(),
               fmt_num(body.friction).c_str());
    const std::string sname = std::string(pre) + "seat";
    PetscCall(read_vec3_option(PetscOptionsObject, comm, sname.c_str(),
                               "Place the structure at contact before the run: move it along this direction (towards the ice) "
                               "until its nearest ice point is at the contact radius dx/2 (x,y,z; its centre is the start)",
                               body.seat_dir, &set));
    body.seat = set;
    PetscCheck(!set || std::fabs(body.seat_dir[0]) + std::fabs(body.seat_dir[1]) + std::fabs(body.seat_dir[2]) > 0, comm,
               PETSC_ERR_USER_INPUT, "%s: the direction must not be zero", sname.c_str());
    const std::string aname = std::string(pre) + "start_at_speed";
    PetscCall(check_option_value(comm, aname.c_str(), "true or false", OptKind::boolean));
    PetscCall(PetscOptionsBool(aname.c_str(),
                               "The structure meets the ice at its full speed from t = 0 on purpose (the seed's scenes do): no "
                               "warning of an impulsive start (bool)", NULL, body.start_at_speed, &body.start_at_speed, NULL));
    if (help_listing()) // the manual lists body 0's options; nothing is built
      break;
    specs.push_back(std::move(body));
  }
  ICEPD_OPT_REAL("-contact_stiffness_factor",
                 "Penalty stiffness per point as a fraction of an interior point's bond stiffness V sum c V_j/|xi_j| (1)",
                 &contact_factor, NULL);
  ICEPD_OPT_REAL("-contact_damping",
                 "Normal contact damping as a fraction of critical for one point on its penalty spring (1); 0 = elastic contact",
                 &contact_damping, NULL);
  ICEPD_OPT_BOOL("-contact_cull",
                 "Skip the distance query of a point that cannot have reached a structure since its last query (the same "
                 "forces, fewer queries)",
                 &cull, NULL);
  ICEPD_OPT_REAL("-contact_friction_slip", "Slip speed above which friction reaches its Coulomb value (m/s)", &friction_slip,
                 NULL);
  PetscOptionsEnd();
  ICEPD_CHECK_RANGE(contact_factor > 0, "-contact_stiffness_factor", contact_factor, "> 0");
  ICEPD_CHECK_RANGE(contact_damping >= 0 && contact_damping <= 1, "-contact_damping", contact_damping, "0 to 1");
  ICEPD_CHECK_RANGE(friction_slip > 0, "-contact_friction_slip", friction_slip, "> 0 m/s");
  PetscFunctionReturn(0);
}

void StructureSet::build(double dx) {
  bodies.clear();
  for (const BodySpec &bs : specs) {
    RigidBody B;
    B.shape = std::make_unique<Union>();
    for (const PartSpec &p : bs.parts) {
      const Vec3 c(p.center[0], p.center[1], p.center[2]);
      switch (p.type) {
      case ShapeType::cylinder:
        B.shape->add(std::make_unique<Cylinder>(c, Vec3(p.axis[0], p.axis[1], p.axis[2]), p.radius, p.length));
        break;
      case ShapeType::sphere:
        B.shape->add(std::make_unique<Sphere>(c, p.radius));
        break;
      case ShapeType::box:
        B.shape->add(
            std::make_unique<BoxShape>(Vec3(p.box.lo[0], p.box.lo[1], p.box.lo[2]), Vec3(p.box.hi[0], p.box.hi[1], p.box.hi[2])));
        break;
      case ShapeType::halfspace:
        B.shape->add(std::make_unique<HalfSpace>(c, Vec3(p.normal[0], p.normal[1], p.normal[2])));
        break;
      case ShapeType::mesh: { // each closed shell one part: world = centre + R^T v
        const Eigen::Matrix3d Rt = body_axes(p).transpose();
        for (const TriMesh &sh : *p.shells) {
          TriMesh w = sh;
          for (Vec3 &v : w.v)
            v = c + Rt * v;
          B.shape->add(std::make_unique<MeshShape>(w));
        }
        break;
      }
      case ShapeType::suboff:
        B.shape->add(std::make_unique<Suboff>(c, Vec3(p.axis[0], p.axis[1], p.axis[2]), Vec3(p.up[0], p.up[1], p.up[2]),
                                              0.5 * dx)); // the contact radius
        break;
      }
    }
    B.shape->bounds(B.lo, B.hi);
    B.motion.t = bs.t;
    for (const auto &v : bs.v)
      B.motion.v.push_back(Vec3(v[0], v[1], v[2]));
    B.friction = bs.friction;
    bodies.push_back(std::move(B));
  }
  load.assign(3 * bodies.size(), 0.0);
  cp.radius = 0.5 * dx; // a point is a cell of size dx
  cp.v_slip = friction_slip;
  cp.zeta = contact_damping;
}

PetscErrorCode StructureSet::seat(MPI_Comm comm, const std::vector<Ijk> &pts, const LatticeFrame &frame) {
  const double dx = frame.dx;
  PetscFunctionBeginUser;
  bool any = false;
  for (BodySpec &bs : specs) {
    if (!bs.seat)
      continue;
    any = true;
    const size_t b = &bs - specs.data();
    Vec3 e(bs.seat_dir[0], bs.seat_dir[1], bs.seat_dir[2]);
    e.normalize();
    // gap(h): the nearest ice point's distance from the surface, minus the contact radius, with the
    // structure moved by h e; it falls as h grows (the structure moves towards the ice).
    const Shape &S = *bodies[b].shape;
    // The ice is shared by the ranks: each gap is the minimum over all of them.
    auto gap = [&](double h, double &g) -> PetscErrorCode {
      PetscFunctionBeginUser;
      g = HUGE_VAL;
      Vec3 n;
      for (const Ijk &q : pts) {
        double p[3];
        frame.position(q, p);
        const Vec3 x(p[0], p[1], p[2]);
        g = std::min(g, S.sdf(x - h * e, &n));
      }
      PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &g, 1, MPI_DOUBLE, MPI_MIN, comm));
      g -= cp.radius;
      PetscFunctionReturn(0);
    };
    double lo = 0, hi = 0, step = dx, g = 0, glo = 0, ghi = 0;
    PetscCall(gap(0, g));
    if (g > 0)
      for (hi = step;; hi *= 2) {
        PetscCall(gap(hi, ghi));
        if (!(ghi > 0 && hi < 1e3 * dx)) break;
        lo = hi;
      }
    else
      for (lo = -step;; lo *= 2) {
        PetscCall(gap(lo, glo));
        if (!(glo <= 0 && lo > -1e3 * dx)) break;
        hi = lo;
      }
    PetscCall(gap(lo, glo));
    PetscCall(gap(hi, ghi));
    PetscCheck(glo > 0 && ghi <= 0, comm, PETSC_ERR_USER_INPUT,
               "-body_%zu_seat: no ice within 1000 dx along the direction (%g, %g, %g)", b, bs.seat_dir[0], bs.seat_dir[1],
               bs.seat_dir[2]);
    for (int it = 0; it < 200 && hi - lo > 1e-15 * dx; ++it) { // bisection to round-off
      const double mid = 0.5 * (lo + hi);
      PetscCall(gap(mid, g));
      (g > 0 ? lo : hi) = mid;
    }
    const double h = lo; // the last position with no overlap
    for (PartSpec &p : bs.parts)
      for (int a = 0; a < 3; ++a) {
        p.center[a] += h * e[a];
        p.box.lo[a] += h * e[a];
        p.box.hi[a] += h * e[a];
      }
    const PartSpec &p0 = bs.parts[0];
    PetscCall(PetscPrintf(
        comm, "IcePD structure %zu seated at contact: moved %.6g m along (%g, %g, %g), centre (%.10g, %.10g, %.10g) m\n", b, h,
        e[0], e[1], e[2], p0.center[0], p0.center[1], p0.center[2]));
  }
  if (any)
    build(2 * cp.radius);
  PetscFunctionReturn(0);
}

PetscErrorCode StructureSet::clear_initial_volume(MPI_Comm comm, std::vector<Ijk> &pts, const LatticeFrame &frame) {
  const double dx = frame.dx;
  PetscFunctionBeginUser;
  if (bodies.empty())
    PetscFunctionReturn(0);
  const size_t before = pts.size();
  std::vector<uint64_t> pressed(bodies.size(), 0);
  std::vector<double> gap(bodies.size(), HUGE_VAL); // each structure's nearest ice point at t = 0 (m)
  pts.erase(std::remove_if(pts.begin(), pts.end(),
                           [&](const Ijk &q) {
                             double p[3];
                             frame.position(q, p);
                             const Vec3 x(p[0], p[1], p[2]);
                             Vec3 n;
                             bool inside = false;
                             for (size_t b = 0; b < bodies.size(); ++b) {
                               const double d = bodies[b].shape->sdf(x, &n);
                               gap[b] = std::min(gap[b], d);
                               if (d < 0)
                                 inside = true;
                               else if (d < cp.radius - 1e-6 * dx)
                                 ++pressed[b]; // not the round-off of a support set at the radius
                             }
                             return inside;
                           }),
            pts.end());
  uint64_t removed = before - pts.size(); // over every rank's part of the ice
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &removed, 1, MPI_UINT64_T, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, pressed.data(), (int)pressed.size(), MPI_UINT64_T, MPI_SUM, comm));
  if (removed)
    PetscCall(PetscPrintf(comm, "IcePD: %zu points inside the structures at t = 0 removed\n", (size_t)removed));
  pressed_at_start = 0;
  for (size_t b = 0; b < bodies.size(); ++b)
    pressed_at_start += pressed[b];
  for (size_t b = 0; b < bodies.size(); ++b)
    if (pressed[b])
      PetscCall(PetscPrintf(comm,
                            "IcePD warning: structure %zu starts overlapping the ice: %zu points lie closer than the contact "
                            "radius %g m to its surface at t = 0 and start pressed (a preload, not a contact the loading made); "
                            "move it by at least dx/2 from the ice if that is not meant\n",
                            b, (size_t)pressed[b], cp.radius));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, gap.data(), (int)gap.size(), MPI_DOUBLE, MPI_MIN, comm));
  // An impulsive start: a structure that moves at t = 0 and reaches the ice within 1 ms (or starts
  // touching it) hits it at full speed; the contact force then jumps to the ice's wave-impedance
  // force at once (an impulsive start split a floe in 10 ms).  A ramp from rest avoids that.
  // Under -ts_type pdadr the velocity only sets the load increments of static states: no impact.
  char ts_type[64] = "";
  PetscBool ts_set;
  PetscCall(PetscOptionsGetString(NULL, NULL, "-ts_type", ts_type, sizeof(ts_type), &ts_set));
  const bool quasi_static = ts_set && !std::strcmp(ts_type, "pdadr");
  for (size_t b = 0; b < bodies.size() && b < specs.size() && !quasi_static; ++b) {
    const Vec3 v0 = bodies[b].motion.velocity(0.0);
    const double speed = std::sqrt(v0.dot(v0)), reach = std::max(gap[b] - cp.radius, 0.0);
    if (speed > 0 && !specs[b].start_at_speed && reach <= speed * 1e-3)
      PetscCall(PetscPrintf(comm,
                            "IcePD warning: structure %zu starts at %g m/s %s the ice (its nearest ice point %.3g m from its "
                            "surface): it meets the ice impulsively, at full speed; a ramp from rest avoids that "
                            "(-body_%zu_velocity 0,0,0,0,T,vx,vy,vz), and -body_%zu_start_at_speed says it is meant\n",
                            b, speed, reach > 0 ? "within 1 ms of" : "against", std::max(gap[b], 0.0), b, b));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode StructureSet::check_speed(MPI_Comm comm, double dt, double dx) const {
  PetscFunctionBeginUser;
  for (size_t b = 0; b < specs.size(); ++b) {
    double vmax = 0;
    for (const auto &v : specs[b].v)
      vmax = std::max(vmax, std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    PetscCheck(vmax * dt <= 0.25 * dx, comm, PETSC_ERR_USER_INPUT,
               "-body_%zu_velocity: %g m/s moves the structure %g m a step (dt %g s), more than dx/4 = %g m, which contact "
               "cannot resolve; allowed: at most %g m/s at this step (or a smaller -ts_dt)",
               b, vmax, vmax * dt, dt, 0.25 * dx, 0.25 * dx / dt);
  }
  PetscFunctionReturn(0);
}

void StructureSet::set_stiffness(double kmax) {
  cp.k = bodies.empty() ? 0.0 : contact_factor * kmax;
}

void StructureSet::forces(size_t n, const double *y4, const double *uv, const double *mass, double t, double *f4) {
  if (bodies.empty())
    return;
  touching = contact_forces(n, y4, uv, mass, t, bodies, cp, f4, load.data(), &tally, cull ? &cache_ : nullptr);
}

double StructureSet::power(double t) const {
  double p = 0;
  for (size_t b = 0; b < bodies.size(); ++b) { // a structure pushes the ice with minus its load
    const Vec3 V = bodies[b].motion.velocity(t);
    for (int a = 0; a < 3; ++a)
      p -= load[3 * b + a] * V[a];
  }
  return p;
}

PetscErrorCode StructureSet::loads(MPI_Comm comm, std::vector<double> &F) const {
  PetscFunctionBeginUser;
  F = load;
  if (!F.empty())
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, F.data(), (int)F.size(), MPI_DOUBLE, MPI_SUM, comm));
  PetscFunctionReturn(0);
}

PetscErrorCode StructureSet::report(MPI_Comm comm) const {
  PetscFunctionBeginUser;
  if (!bodies.empty())
    PetscCall(PetscPrintf(
        comm, "IcePD contact: %zu structure(s), penalty stiffness %.4g N/m per point (%g x the stiffest point's bonds)\n",
        bodies.size(), cp.k, contact_factor));
  PetscFunctionReturn(0);
}

PetscErrorCode StructureSet::report_friction(MPI_Comm comm, FILE *summary, bool warn) const {
  PetscFunctionBeginUser;
  unsigned long sc[2] = {sliding_steps, capped_steps};
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sc, 2, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  if (sc[0] == 0)
    PetscFunctionReturn(0);
  const double frac = (double)sc[1] / (double)sc[0];
  if (summary) // rank 0's
    std::fprintf(summary, "friction_capped_fraction: %.4g\n", frac);
  if (summary)
    std::fprintf(summary, "friction_cap_share: %.4g\n", cp.cap);
  if (warn && frac > 0.01)
    PetscCall(PetscPrintf(comm,
                          "IcePD warning: friction: on %.1f %% of the sliding contacts (point-steps) the explicit step's cap "
                          "%.3g m s / dt (s the slip speed; the share that keeps this step, %.3g of the stable limit, stable: "
                          "structures/contact.hpp) held the friction below mu fn, so the tangential load is low there; a smaller "
                          "-pd_dt_safety raises the cap (the share is 1 at 0.67 of the limit and below, and m s / dt grows as 1/dt)\n",
                          100 * frac, cp.cap, cp.fraction));
  PetscFunctionReturn(0);
}

PetscErrorCode StructureSet::cull_totals(MPI_Comm comm, unsigned long *queries, unsigned long *skipped) const {
  unsigned long qs[2] = {queries_before, skipped_before};
  PetscFunctionBeginUser;
  for (const ContactCache &c : cache_)
    qs[0] += c.queries, qs[1] += c.skipped;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, qs, 2, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  *queries = qs[0], *skipped = qs[1];
  PetscFunctionReturn(0);
}

PetscErrorCode StructureSet::report_cull(MPI_Comm comm) const {
  PetscFunctionBeginUser;
  if (bodies.empty() || !cull)
    PetscFunctionReturn(0);
  unsigned long qs[2];
  PetscCall(cull_totals(comm, &qs[0], &qs[1]));
  PetscCall(PetscPrintf(comm, "IcePD contact: %lu distance queries, %lu skipped by the cull (%.1f %%)\n", qs[0], qs[1],
                        100.0 * (double)qs[1] / std::max(1.0, (double)(qs[0] + qs[1]))));
  PetscFunctionReturn(0);
}

} // namespace icepd

namespace icepd {
// The sides a structure can arrive from (bits as in reach()).  Moving along +e_a only (every
// velocity a non-negative multiple of e_a), a structure's material point that reaches a lattice
// point q passed dx earlier through q's neighbour q - dx e_a: while that neighbour is in place
// (intact), the structure touches it first, and reaches q only once it has been pushed aside by
// about dx, far past the critical stretch of its bonds, q's bond to it included.
static uint8_t approach_sides(const Motion &m) {
  int axis = -1, sign = 0;
  for (const Vec3 &v : m.v) {
    const double vn = v.norm();
    if (vn == 0)
      continue;
    int a = 0;
    v.cwiseAbs().maxCoeff(&a);
    const int sg = v[a] > 0 ? 1 : -1;
    if (std::fabs(v[a]) < vn * (1 - 1e-12) || (axis >= 0 && (a != axis || sg != sign)))
      return 0x3f; // not along one lattice axis one way
    axis = a, sign = sg;
  }
  if (axis < 0)
    return 0x3f; // at rest: the ice moves into it from any side
  return (uint8_t)(1u << (2 * axis + (sign > 0 ? 0 : 1))); // from -e_a when moving +e_a
}

size_t StructureSet::reach(size_t n, const double *X0, double t_end, std::vector<uint8_t> &mark,
                           const std::vector<Vec3> &ice_v) const {
  mark.assign(n, 0);
  size_t count = 0;
  for (const RigidBody &B : bodies) {
    // the displacement's extremes: at the velocity breakpoints and on a fine sampling between
    std::vector<double> ts = B.motion.t;
    const int ns = 1000;
    for (int k = 0; k <= ns; ++k)
      ts.push_back(t_end * k / ns);
    Vec3 dlo = Vec3::Zero(), dhi = Vec3::Zero();
    std::vector<Vec3> rel(1, Vec3::Zero()); // the structure's motion relative to the ice: itself, and minus each ice velocity
    for (const Vec3 &v : ice_v)
      rel.push_back(v);
    double vice = 0;
    for (const Vec3 &v : ice_v)
      vice = std::max(vice, v.norm());
    for (double t : ts) {
      if (t < 0 || t > t_end)
        continue;
      for (const Vec3 &w : rel) {
        const Vec3 d = B.motion.displacement(t) - w * t;
        dlo = dlo.cwiseMin(d);
        dhi = dhi.cwiseMax(d);
      }
    }
    // one sampling interval's travel at the largest speed, so nothing between samples is missed
    double vmax = 0;
    for (const Vec3 &v : B.motion.v)
      vmax = std::max(vmax, v.norm());
    const double pad = cp.radius + (vmax + vice) * t_end / ns;
    const Vec3 lo = B.lo + dlo - Vec3::Constant(pad), hi = B.hi + dhi + Vec3::Constant(pad);
    const uint8_t sides = vice > 0 ? (uint8_t)0x3f : approach_sides(B.motion);
    for (size_t i = 0; i < n; ++i) {
      const double *p = X0 + 3 * i;
      if (p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1] && p[2] >= lo[2] && p[2] <= hi[2]) {
        count += !mark[i];
        mark[i] |= sides;
      }
    }
  }
  return count;
}
PetscErrorCode StructureSet::save_state(MPI_Comm comm, StateRecord &r) const {
  PetscFunctionBeginUser;
  unsigned long c[2] = {sliding_steps, capped_steps}, q, sk;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, c, 2, MPI_UNSIGNED_LONG, MPI_SUM, comm));
  PetscCall(cull_totals(comm, &q, &sk));
  r.set("k_contact", cp.k);
  r.set("sliding_steps", (long long)c[0]);
  r.set("capped_steps", (long long)c[1]);
  r.set("penalty_points", (long long)penalty_points);
  r.set("contact_queries", (long long)q);
  r.set("contact_queries_skipped", (long long)sk);
  PetscFunctionReturn(0);
}

PetscErrorCode StructureSet::load_state(MPI_Comm comm, const StateRecord &r) {
  long long a, b;
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCall(r.get(comm, "k_contact", &cp.k));
  PetscCall(r.get(comm, "sliding_steps", &a));
  PetscCall(r.get(comm, "capped_steps", &b));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  sliding_steps = rank ? 0 : (unsigned long)a, capped_steps = rank ? 0 : (unsigned long)b;
  long long pp = 0, q = 0, sk = 0;
  if (r.has("penalty_points")) { // an older checkpoint has none: the counts start at the restart
    PetscCall(r.get(comm, "penalty_points", &pp));
    PetscCall(r.get(comm, "contact_queries", &q));
    PetscCall(r.get(comm, "contact_queries_skipped", &sk));
  }
  penalty_points = (unsigned long)pp; // the set-up's, the same on every rank
  queries_before = rank ? 0 : (unsigned long)q, skipped_before = rank ? 0 : (unsigned long)sk; // the run's so far, on rank 0
  PetscFunctionReturn(0);
}

} // namespace icepd
