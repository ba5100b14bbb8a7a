#!/usr/bin/env bash
# Four-point-bending study (benchmark, not a test): Table 1 against the calibrated s0, the
# mass-scaling check, support radius and spacing sensitivity.  Runs one after another;
# results in output/fpb_study/<case>/ and the table/plot from postprocess/plot_fpb.py.
#   bash bench/studies/fpb_study.sh [case ...]      (default: all cases below, in order)
set -euo pipefail
cd "$(dirname "$0")/../.."
ICEPD=${ICEPD:-build/bin/icepd}
OUT=output/fpb_study
RAMP="0,0,0,0,0.04,0,0,0.003" # rest to 3 mm/s over 0.04 s, about one period of the first bending mode
HALF="0,0,0,0,0.04,0,0,0.0015" # half the rate, the same ramp time
mkdir -p $OUT
# Calibration: failure is stretch-controlled, so the peak force scales with s0; the s0 that hits
# the experiment's 6.286 kN is s0 = 1.5e-4 x 6286 / (peak at s0 = 1.5e-4), checked by a run with it.
peak() { python3 -c "
import csv,sys
r=list(csv.DictReader(open('$OUT/'+sys.argv[1]+'/load.csv')))
print(max(-(float(x['body0_Fz_N'])+float(x['body1_Fz_N'])) for x in r))" "$1"; }
calibrated() { python3 -c "import sys; print('%.4g' % (1.5e-4 * 6286.0 / float(sys.argv[1])))" "$(peak "$1")"; }

run() { # name, then icepd options
  local name=$1; shift
  echo "== $name: $*"
  $ICEPD -body_0_velocity $RAMP -body_1_velocity $RAMP -monitor_progress_interval 60 -output_dir $OUT/$name "$@" \
    > $OUT/$name.log 2>&1 && grep -E "IcePD (done|load: structure 0)" $OUT/$name.log || { echo "$name FAILED:"; tail -n 1 $OUT/$name.log; }
}
# supports of radius R at dx = 0.04: the nearest points exactly at contact distance dx/2 at t = 0
radius() {
  python3 - "$1" <<'PY'
import math, sys
R, dx = float(sys.argv[1]), 0.04
zl = 0.02 - (R + dx / 2)
zu = 0.38 + math.sqrt((R + dx / 2) ** 2 - (dx / 2) ** 2)
print(" ".join("-body_%d_radius %g -body_%d_center %s,0.18,%.10f" % (b, R, b, x, z)
               for b, (x, z) in enumerate([(1.66, zl), (2.66, zl), (0.16, zu), (4.16, zu)])))
PY
}
cases=${*:-"d040_s150 d040_cal d040_cal_S1 d040_cal_R025 d040_cal_R100 d040_table1 d020_s150 d020_cal"}
S0_CAL_040=$( [ -f $OUT/s0_cal_dx040.txt ] && awk "{print \$NF}" $OUT/s0_cal_dx040.txt || true)
for c in $cases; do
  case $c in
    # is the calibrated peak quasi-static? the preset (mass scale 4, contact damping 0.5), then
    # without contact damping, at real inertia, and at half the loading rate (1.5 mm/s, the same
    # 0.04 s ramp); postprocess/fpb_primary.py reads them
    q040_base)     run $c -scene four_point_bending_calibrated_dx040 -monitor_energy_every 10 ;;
    q040_z0)       run $c -scene four_point_bending_calibrated_dx040 -monitor_energy_every 10 -contact_damping 0 ;;
    q040_S1)       run $c -scene four_point_bending_calibrated_dx040 -monitor_energy_every 10 -pd_mass_scale 1 ;;
    q040_half)     run $c -scene four_point_bending_calibrated_dx040 -monitor_energy_every 10 -body_0_velocity $HALF -body_1_velocity $HALF -ts_max_time 0.9 ;;
    # the first broken bond at dx = 0.02 m (the preset's s0, to just past it): the first-break calibration there
    q020_base)     run $c -scene four_point_bending_calibrated -monitor_energy_every 10 -ts_max_time 0.34 ;;
    # the first-break calibrated presets (s0 = 6.286 kN / first-break load x the s0 that gave it), to their end
    fb040)         run $c -scene four_point_bending_calibrated_dx040 -monitor_energy_every 10 ;;
    fb020)         run $c -scene four_point_bending_calibrated -monitor_energy_every 10 ;;
    # the presets' fracture-aware step against the fixed 0.6 of the limit they had before (docs/design.md, "A step for fracture")
    fb040_fixed06) run $c -scene four_point_bending_calibrated_dx040 -monitor_energy_every 10 -pd_dt_safety 0.6 -pd_dt_fracture 0 ;;
    fb020_fixed06) run $c -scene four_point_bending_calibrated -monitor_energy_every 10 -pd_dt_safety 0.6 -pd_dt_fracture 0 ;;
    d040_table1)   run $c -scene four_point_bending_dx040 -pd_mass_scale 100 -ts_max_time 6 ;;
    d040_s150)     run $c -scene four_point_bending_dx040 -pd_s0 1.5e-4 -pd_mass_scale 4 -ts_max_time 0.6 ;;
    d040_cal)      S0_CAL_040=$(calibrated d040_s150); echo "calibrated s0 at dx = 0.04: $S0_CAL_040" | tee $OUT/s0_cal_dx040.txt
                   run $c -scene four_point_bending_dx040 -pd_s0 $S0_CAL_040 -pd_mass_scale 4 -ts_max_time 0.5 ;;
    d040_cal_S1)   run $c -scene four_point_bending_dx040 -pd_s0 $S0_CAL_040 -pd_mass_scale 1 -ts_max_time 0.5 ;;
    d040_cal_R025) run $c -scene four_point_bending_dx040 -pd_s0 $S0_CAL_040 -pd_mass_scale 4 -ts_max_time 0.5 $(radius 0.025) ;;
    d040_cal_R100) run $c -scene four_point_bending_dx040 -pd_s0 $S0_CAL_040 -pd_mass_scale 4 -ts_max_time 0.5 $(radius 0.1) ;;
    d020_s150)     run $c -scene four_point_bending -pd_s0 1.5e-4 -pd_mass_scale 4 -ts_max_time 0.55 ;;
    d025_s150)     run $c -scene four_point_bending_dx025 -pd_s0 1.5e-4 -pd_mass_scale 4 -ts_max_time 0.55 ;;
    d025_cal)      S0_CAL_025=$(calibrated d025_s150); echo "calibrated s0 at dx = 0.025: $S0_CAL_025" | tee $OUT/s0_cal_dx025.txt
                   run $c -scene four_point_bending_dx025 -pd_s0 $S0_CAL_025 -pd_mass_scale 4 -ts_max_time 0.5 ;;
    d025_cal2)     # second step of the calibration, from the low side: peak ~ s0 there (docs/four_point_bending.md)
                   run $c -scene four_point_bending_dx025 -pd_s0 ${S0_025_2:-1.23e-4} -pd_mass_scale 4 -ts_max_time 0.5 ;;
    d020_cal2)     # second step from the low side, as at dx = 0.025 (docs/four_point_bending.md)
                   run $c -scene four_point_bending -pd_s0 ${S0_020_2:-1.29e-4} -pd_mass_scale 4 -ts_max_time 0.42 ;;
    # one s0 at three spacings (issue 4's convergence plot): the dx = 0.02 calibration, 1.29e-4
    d025_s129)     run $c -scene four_point_bending_dx025 -pd_s0 1.29e-4 -pd_mass_scale 4 -ts_max_time 0.42 ;;
    d015_s129)     run $c -scene four_point_bending_dx015 -pd_s0 1.29e-4 -pd_mass_scale 4 -ts_max_time 0.42 ;;
    # the beam's real cross-section at any dx (issue 13): -pd_dx_fill z makes its 0.39 m height whole
    # cells (dx 0.0195 and 0.024375 m) and centres the cells in the box (symmetric supports),
    # -pd_section_fill y its 0.36 m width exact through the masses and bond stiffness; d020_s129 and
    # d025_s129 are the same s0 on the plain lattices with today's code, the controls
    h020_s129)     run $c -scene four_point_bending -pd_dx_fill z -pd_section_fill y -pd_s0 1.29e-4 -pd_mass_scale 4 -ts_max_time 0.42 ;;
    h025_s129)     run $c -scene four_point_bending -pd_dx 0.025 -pd_dx_fill z -pd_section_fill y -pd_s0 1.29e-4 -pd_mass_scale 4 -ts_max_time 0.42 ;;
    d020_s129)     run $c -scene four_point_bending -pd_s0 1.29e-4 -pd_mass_scale 4 -ts_max_time 0.42 ;;
    d020_cal)      S0_CAL_020=$(calibrated d020_s150); echo "calibrated s0 at dx = 0.02: $S0_CAL_020" | tee $OUT/s0_cal_dx020.txt
                   run $c -scene four_point_bending -pd_s0 $S0_CAL_020 -pd_mass_scale 4 -ts_max_time 0.5 ;;
    *) echo "unknown case $c" >&2; exit 2 ;;
  esac
done
