#!/usr/bin/env bash
# Ice-sheet study (benchmark, not a test): the cylinder and SUBOFF scenes at the resolutions this
# machine affords, Table 1 against the s0 calibrated on the four-point bending, mass scaling and
# repulsion checks, and the through-thickness resolution of the SUBOFF sheet.  Results in
# output/sheet_study/<case>/ (+ <case>.log); tables and figures from postprocess/sheet_report.py.
#   bash bench/studies/sheet_study.sh case ...        (cases below; NP=2 runs a case on 2 ranks)
set -euo pipefail
cd "$(dirname "$0")/../.."
ICEPD=${ICEPD:-build/bin/icepd}
OUT=output/sheet_study
mkdir -p $OUT
S0_CAL=1.163e-4 # four-point bending calibrated at dx = 0.04 m (the nearest spacing to the coarse sheets)
S0_CAL_020=1.29e-4 # ... at dx = 0.02 m
run() { # name, then icepd options
  local name=$1; shift
  local mpi=()
  [ "${NP:-1}" -gt 1 ] && mpi=(mpiexec --oversubscribe $( [ "$(id -u)" = 0 ] && echo --allow-run-as-root ) -n "$NP")
  echo "== $name: $*"
  "${mpi[@]}" $ICEPD -monitor_progress_interval 60 -output_dir $OUT/$name "$@" > $OUT/$name.log 2>&1 &&
    grep -E "IcePD (done|cracks: first|load: structure 0)" $OUT/$name.log || { echo "$name FAILED:"; tail -n 2 $OUT/$name.log; }
}
for c in "$@"; do
  case $c in
    cyl050_t1)    run $c -scene cylinder_penetration_dx050 ;;
    cyl050_norep) run $c -scene cylinder_penetration_dx050 -pd_repulsion 0 ;;
    cyl050_S4)    run $c -scene cylinder_penetration_dx050 -pd_mass_scale 4 ;;
    cyl050_cal)   run $c -scene cylinder_penetration_dx050 -pd_s0 $S0_CAL ;;
    # the lattice turned under the fixed plate (issue 13): do the cracks turn with the grid?
    cyl050_turn0)  run $c -scene cylinder_penetration_dx050 ;;
    cyl050_turn22) run $c -scene cylinder_penetration_dx050 -pd_lattice_angle 22.5 ;;
    cyl050_turn30) run $c -scene cylinder_penetration_dx050 -pd_lattice_angle 30 ;;
    cyl050_turn45) run $c -scene cylinder_penetration_dx050 -pd_lattice_angle 45 ;;
    # water under the sheet (issue 13): a Winkler foundation rho_w g (sea water), edges clamped or free (a floating sheet)
    # the horizon factor as a knob at dx = 0.05 m (m = 4 is cyl050_t1), all at the preset's step fraction
    cyl050_m3)     run $c -scene cylinder_penetration_dx050 -pd_horizon_factor 3 ;;
    cyl050_m4)     run $c -scene cylinder_penetration_dx050 ;;
    cyl050_m5)     run $c -scene cylinder_penetration_dx050 -pd_horizon_factor 5 ;;
    cyl050_m6)     run $c -scene cylinder_penetration_dx050 -pd_horizon_factor 6 ;;
    cyl050_found)  run $c -scene cylinder_penetration_dx050 -sheet_foundation 1.005e4 ;;
    cyl050_float)  run $c -scene cylinder_penetration_dx050 -sheet_edges free -sheet_foundation 1.005e4 ;;
    cyl033_float)  run $c -scene cylinder_penetration_dx033 -sheet_edges free -sheet_foundation 1.005e4 ;;
    # the lattice's points moved off their sites (issue 13): do the cracks still follow the grid's
    # lines?  The CSR kernel in double (the sweep needs the regular lattice) and no repulsion (its
    # contact distance is the regular lattice's), so the references run so too; the cylinder
    # seated (moved down until the nearest point is at the contact radius), since a perturbed
    # bottom layer would otherwise start pressed.
    cyl050_csr_turn0)    run $c -scene cylinder_penetration_dx050 -pd_bond_kernel csr -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 ;;
    cyl050_csr_turn22)   run $c -scene cylinder_penetration_dx050 -pd_bond_kernel csr -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 -pd_lattice_angle 22.5 ;;
    cyl050_p10_turn0)    run $c -scene cylinder_penetration_dx050 -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 -pd_lattice_perturb 0.1 ;;
    cyl050_p05_turn22)   run $c -scene cylinder_penetration_dx050 -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 -pd_lattice_angle 22.5 -pd_lattice_perturb 0.05 ;;
    cyl050_p05s2_turn22) run $c -scene cylinder_penetration_dx050 -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 -pd_lattice_angle 22.5 -pd_lattice_perturb 0.05 -pd_lattice_perturb_seed 2 ;;
    cyl050_p10_turn22)   run $c -scene cylinder_penetration_dx050 -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 -pd_lattice_angle 22.5 -pd_lattice_perturb 0.1 ;;
    cyl050_p10s2_turn0)  run $c -scene cylinder_penetration_dx050 -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 -pd_lattice_perturb 0.1 -pd_lattice_perturb_seed 2 ;;
    cyl050_p10s3_turn0)  run $c -scene cylinder_penetration_dx050 -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 -pd_lattice_perturb 0.1 -pd_lattice_perturb_seed 3 ;;
    cyl050_p10s2_turn22) run $c -scene cylinder_penetration_dx050 -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 -pd_lattice_angle 22.5 -pd_lattice_perturb 0.1 -pd_lattice_perturb_seed 2 ;;
    cyl050_p10s3_turn22) run $c -scene cylinder_penetration_dx050 -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 -pd_lattice_angle 22.5 -pd_lattice_perturb 0.1 -pd_lattice_perturb_seed 3 ;;
    cyl050_p20s2_turn22) run $c -scene cylinder_penetration_dx050 -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 -pd_lattice_angle 22.5 -pd_lattice_perturb 0.2 -pd_lattice_perturb_seed 2 ;;
    cyl050_p20s3_turn22) run $c -scene cylinder_penetration_dx050 -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 -pd_lattice_angle 22.5 -pd_lattice_perturb 0.2 -pd_lattice_perturb_seed 3 ;;
    cyl050_p20_turn0)    run $c -scene cylinder_penetration_dx050 -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 -pd_lattice_perturb 0.2 ;;
    cyl050_p20s2_turn0)  run $c -scene cylinder_penetration_dx050 -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 -pd_lattice_perturb 0.2 -pd_lattice_perturb_seed 2 ;;
    cyl050_p20_turn22)   run $c -scene cylinder_penetration_dx050 -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 -pd_lattice_angle 22.5 -pd_lattice_perturb 0.2 ;;
    cyl033_csr_turn0)    run $c -scene cylinder_penetration_dx033 -pd_bond_kernel csr -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 ;;
    cyl033_p10_turn0)    run $c -scene cylinder_penetration_dx033 -pd_bond_precision double -pd_repulsion 0 -body_0_seat 0,0,1 -pd_lattice_perturb 0.1 ;;
    cyl033_turn0)  run $c -scene cylinder_penetration_dx033 ;;
    cyl033_turn22) run $c -scene cylinder_penetration_dx033 -pd_lattice_angle 22.5 ;;
    cyl033_t1)    run $c -scene cylinder_penetration_dx033 ;;
    cyl033_cal)   run $c -scene cylinder_penetration_dx033 -pd_s0 $S0_CAL ;;
    cyl025_t1)    run $c -scene cylinder_penetration_dx025 ;;
    cyl020_t1)    run $c -scene cylinder_penetration ;;
    # SUBOFF: mass scaling on the strip (2 layers, dx = 0.01 m, repulsion off)
    strip_S400)   run $c -scene submarine_surfacing_strip -pd_mass_scale 400 ;;
    strip_S100)   run $c -scene submarine_surfacing_strip -pd_mass_scale 100 ;;
    strip_S25)    run $c -scene submarine_surfacing_strip -pd_mass_scale 25 ;;
    # real inertia on the strip: all three stages; Table 1 and the calibrated s0
    strip_S1)     run $c -scene submarine_surfacing_strip -pd_mass_scale 1 -snapshot_times 0.05,0.3,0.9,1.05 ;;
    strip_cal_S1) run $c -scene submarine_surfacing_strip -pd_mass_scale 1 -snapshot_times 0.05,0.3,0.9,1.05 -pd_s0 $S0_CAL_020 ;;
    sub_S25)      run $c -scene submarine_surfacing -pd_mass_scale 25 ;;
    # through-thickness resolution on the strip: 2 layers against 3, over the sail stage
    strip_L2)     run $c -scene submarine_surfacing_strip -pd_mass_scale 25 -ts_max_time 0.3 -snapshot_times 0.1,0.3 ;;
    strip_L3)     run $c -scene submarine_surfacing_strip -pd_mass_scale 25 -ts_max_time 0.3 -snapshot_times 0.1,0.3 -pd_dx 0.006666666666667 ;;
    sub_t1)       run $c -scene submarine_surfacing ;;
    sub_cal)      run $c -scene submarine_surfacing -pd_s0 $S0_CAL_020 ;;
    *) echo "unknown case $c" >&2; exit 2 ;;
  esac
done
