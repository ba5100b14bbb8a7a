"""LAMMPS (peri/pmb) beside IcePD: the package, and the same lattice and material as its input."""
import math, os, shutil, subprocess

E, NU, RHO, DX, M = 5.0e9, 0.25, 900.0, 0.02, 4.0  # Table 1 ice (Pa, -, kg/m^3), the beam's spacing (m), delta / dx


def ensure_lammps():
    if shutil.which("lmp"):
        return
    print("LAMMPS not found: installing the Debian package 'lammps'", flush=True)
    sudo = [] if os.geteuid() == 0 else ["sudo"]
    subprocess.run(sudo + ["apt-get", "install", "-y", "-q", "lammps"], check=True)


def lammps_lattice(dx, nx, ny, nz, s0, cut_rel):
    """LAMMPS input lines for a simple cubic block of nx x ny x nz points at cell centres, Table 1
    ice in peri/pmb (c = 18 k / (pi delta^4), delta = M dx, alpha = 0).  The cut-off is
    delta (1 + cut_rel) so the neighbours at exactly delta are in; their partial volume is then
    1/2 + 4 cut_rel instead of IcePD's 1/2 (bench/studies/lammps_fracture.py measures what that does)."""
    k = E / (3 * (1 - 2 * NU))
    delta = M * dx
    c = 18 * k / (math.pi * delta ** 4)
    return f"""units si
atom_style peri
atom_modify map array
boundary s s s
lattice sc {dx} origin 0.5 0.5 0.5
region box block 0 {nx} 0 {ny} 0 {nz}
create_box 1 box
create_atoms 1 box
pair_style peri/pmb
pair_coeff * * {c:.17e} {delta * (1 + cut_rel):.17e} {s0} 0.0
set group all density {RHO}
set group all volume {dx ** 3:.9e}
"""
