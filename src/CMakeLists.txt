# Physics kernels and bond storage: plain C++ on plain arrays, no PETSc (unit-testable, profilable).
add_library(icepd_kernels STATIC
  physics/pmb.cpp
  physics/repulsion.cpp
  physics/stability.cpp
  bonds/lattice.cpp
  bonds/family.cpp
  bonds/sweep.cpp
  structures/shape.cpp
  structures/suboff.cpp
  monitors/crack_rings.cpp
  structures/contact.cpp)
target_include_directories(icepd_kernels PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(icepd_kernels PUBLIC Eigen3::Eigen)
target_compile_options(icepd_kernels PRIVATE -O3 -fopenmp-simd -fno-math-errno)

# PETSc plumbing: DMSwarm, TS, monitors, output, options.
add_library(icepd_app STATIC
  app/errors.cpp
  app/options.cpp
  app/simulation.cpp
  app/distribute.cpp
  integrate/pdverlet.cpp
  monitors/monitors.cpp
  io/files.cpp
  io/fields_h5.cpp)
target_include_directories(icepd_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${METIS_INCLUDE_DIR})
target_compile_definitions(icepd_app PRIVATE ICEPD_OPTIONS_DIR="${ICEPD_OPTIONS_DIR}")
target_link_libraries(icepd_app PUBLIC icepd_kernels PkgConfig::PETSC MPI::MPI_CXX
  ${HDF5_C_LIBRARIES} ${METIS_LIBRARY} Eigen3::Eigen)
target_include_directories(icepd_app SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS})

add_executable(icepd main.cpp)
target_link_libraries(icepd PRIVATE icepd_app)
set_target_properties(icepd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(kernel_bench ${CMAKE_SOURCE_DIR}/bench/kernel_bench.cpp)
target_link_libraries(kernel_bench PRIVATE icepd_kernels)
set_target_properties(kernel_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
