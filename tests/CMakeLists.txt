# Unit tests: kernels and formulas, no PETSc.
foreach(t test_formulas test_kernels test_structures test_suboff test_mesh test_cracks test_repulsion test_stability test_sweep test_partition test_strength)
  add_executable(${t} unit/${t}.cpp)
  target_link_libraries(${t} PRIVATE icepd_kernels)
  add_test(NAME unit.${t} COMMAND ${t})
  set_tests_properties(unit.${t} PROPERTIES LABELS "unit" TIMEOUT 60)
endforeach()

add_executable(test_sweep_portable unit/test_sweep.cpp) # the same test on the sweep's portable loops
target_link_libraries(test_sweep_portable PRIVATE icepd_bonds_portable)
add_test(NAME unit.test_sweep_portable COMMAND test_sweep_portable)
set_tests_properties(unit.test_sweep_portable PROPERTIES LABELS "unit" TIMEOUT 60)

# Command-line tests: run the icepd executable and check its output files.
set(cli_env "ICEPD=$<TARGET_FILE:icepd>;ICEPD_STL=$<TARGET_FILE:icepd_stl>;PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}/cli:${CMAKE_SOURCE_DIR}/python;ICEPD_OPTIONS_DIR=${CMAKE_SOURCE_DIR}/options;OMPI_MCA_rmaps_base_oversubscribe=1")
foreach(t wave ts_types energy failure bad_input eval_count repulsion options monitors write_failure energy_springs contact_cull checkpoint option_fuzz hard_cases foundation mesh_body precrack step_reach fragment_storm fill friction perturb fracture_step precision ensemble_compare ensemble compression adr warnings)
  add_test(NAME cli.${t} COMMAND ${ICEPD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_${t}.py)
  set_tests_properties(cli.${t} PROPERTIES ENVIRONMENT "${cli_env}" LABELS "cli" TIMEOUT 120 SKIP_RETURN_CODE 77)
endforeach()



# The options reference (docs/options.md) is what icepd -help gives, and -help lists every numbered family
add_test(NAME docs.options_reference COMMAND ${ICEPD_PYTHON} ${CMAKE_SOURCE_DIR}/postprocess/options_reference.py --check)
set_tests_properties(docs.options_reference PROPERTIES ENVIRONMENT "${cli_env}" LABELS "docs" TIMEOUT 60)

# Four-point bending, elastic check against beam theory, without and with the surface correction
foreach(mode none directional)
  add_test(NAME cli.fpb_elastic_${mode} COMMAND ${ICEPD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_fpb_elastic.py ${mode})
  set_tests_properties(cli.fpb_elastic_${mode} PROPERTIES ENVIRONMENT "${cli_env}" LABELS "cli;fpb" TIMEOUT 300)
endforeach()
add_test(NAME cli.fpb_regression COMMAND ${ICEPD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_fpb_regression.py)
set_tests_properties(cli.fpb_regression PROPERTIES ENVIRONMENT "${cli_env}" LABELS "cli;fpb" TIMEOUT 300)
add_test(NAME cli.mpi COMMAND ${ICEPD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_mpi.py)
set_tests_properties(cli.mpi PROPERTIES ENVIRONMENT "${cli_env}" LABELS "cli;mpi" TIMEOUT 300)

# The quasi-static beam preset (-ts_type pdadr) to failure: its first failure where s0 was fitted
# and its peak (about 4.5 min on one core: labelled long, which the quick start's suite skips)
add_test(NAME cli.fpb_static COMMAND ${ICEPD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_fpb_static.py)
set_tests_properties(cli.fpb_static PROPERTIES ENVIRONMENT "${cli_env}" LABELS "cli;fpb;long" TIMEOUT 1800)

# Ice sheets: the qualitative sequence of the seed's two scenes at coarse resolution (2 ranks each)
foreach(mode cylinder submarine)
  add_test(NAME cli.sheet_${mode} COMMAND ${ICEPD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sheet_smoke.py ${mode})
  set_tests_properties(cli.sheet_${mode} PROPERTIES ENVIRONMENT "${cli_env}" LABELS "cli;sheet;mpi" TIMEOUT 300)
endforeach()
# Eigen's dense solver under -march=native trips GCC 12's maybe-uninitialized inside its AVX-512 headers
target_compile_options(test_stability PRIVATE -Wno-maybe-uninitialized)

# Unit tests of the PETSc layers: the decomposition (partition and halo) on 1, 2 and 3 ranks, and
# option reading with its precedence (presets, variants, command line).
add_executable(test_decomposition unit_petsc/test_decomposition.cpp)
target_link_libraries(test_decomposition PRIVATE icepd_model)
foreach(n 1 2 3)
  add_test(NAME unit.test_decomposition_${n} COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${n} --oversubscribe
           $<TARGET_FILE:test_decomposition>)
  set_tests_properties(unit.test_decomposition_${n} PROPERTIES LABELS "unit;mpi" TIMEOUT 60
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()
# The rows each rank writes of a point file (io/h5_util.hpp), on 1, 2, 3 and 5 ranks.
add_executable(test_rows unit_petsc/test_rows.cpp)
target_link_libraries(test_rows PRIVATE icepd_io)
foreach(n 1 2 3 5)
  add_test(NAME unit.test_rows_${n} COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${n} --oversubscribe
           $<TARGET_FILE:test_rows>)
  set_tests_properties(unit.test_rows_${n} PROPERTIES LABELS "unit;mpi" TIMEOUT 60
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()
add_executable(test_options unit_petsc/test_options.cpp)
target_link_libraries(test_options PRIVATE icepd_app)
add_test(NAME unit.test_options COMMAND test_options)
set_tests_properties(unit.test_options PROPERTIES LABELS "unit" TIMEOUT 60)

# Time limits: 8 times each test's cost as measured in a whole-suite run here (ctest -j2, both
# cores busy), at least 60 s.  A suite run on a machine loaded by other work (two
# extra busy processes on these 2 cores: docs/verification.md) takes up to about 3 times as long;
# 8 leaves room beyond that, and a hang still ends.  (OpenMPI's mpi_yield_when_idle is not set: on
# these cores with two busy processes beside it, a 2-rank run took 13.0 s with it against 1.6 s
# without, and 0.76 s unloaded.)  Seconds:
set(ICEPD_TEST_COST
    cli.option_fuzz 120 cli.mesh_body 105 cli.checkpoint 75 cli.fpb_elastic_directional 50 cli.friction 46
    cli.fracture_step 42 cli.mpi 40 cli.bad_input 50 cli.hard_cases 34 cli.contact_cull 30 cli.energy 24
    cli.fpb_regression 21 cli.sheet_submarine 18 cli.ts_types 14 unit.test_stability 12 cli.fragment_storm 12
    cli.perturb 11 cli.write_failure 11 cli.fpb_elastic_none 10 cli.options 9 cli.precrack 8 cli.energy_springs 8
    cli.ensemble 55 cli.sheet_cylinder 7 cli.wave 7 cli.precision 6 cli.step_reach 5 cli.repulsion 6 cli.fill 5
    cli.adr 61 cli.compression 4 cli.warnings 7)
list(LENGTH ICEPD_TEST_COST n_cost)
math(EXPR last "${n_cost} - 1")
foreach(k RANGE 0 ${last} 2)
  math(EXPR kv "${k} + 1")
  list(GET ICEPD_TEST_COST ${k} name)
  list(GET ICEPD_TEST_COST ${kv} cost)
  math(EXPR limit "8 * ${cost}")
  if(limit LESS 60)
    set(limit 60)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${limit})
endforeach()


# The Python package the scripts, the reports and these tests read runs with, on inputs known by hand
add_test(NAME py.icepd_package COMMAND ${ICEPD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_icepd_package.py)
set_tests_properties(py.icepd_package PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python" LABELS "python" TIMEOUT 60)
