add_library(ripples
  math/gsl_setup.cpp
  math/power_moment.cpp
  math/filon_legendre.cpp
  transport/transport_laws.cpp
  transport/power_law.cpp
  transport/tabulated.cpp
  dispersion/dispersion_relation.cpp
  dispersion/closed_form.cpp
  dispersion/quadrature.cpp
  dispersion/summary.cpp
  dispersion/intervals.cpp
  io/params.cpp
  io/output.cpp
  io/journal.cpp
  io/binary.cpp
  sweep/grid.cpp
  sweep/runner.cpp
  sweep/critical_hop.cpp
  sweep/engines.cpp
  splash/law_tables.cpp
  splash/automaton.cpp
  splash/automaton_stage.cpp
  splash/growth.cpp
  splash/fluxes.cpp
  splash/emergence.cpp
  io/netcdf.cpp
  calibrate/events.cpp
  calibrate/declustering.cpp
  calibrate/measure.cpp
  calibrate/fit.cpp
  calibrate/table.cpp
  calibrate/mean_law.cpp
  calibrate/synthetic.cpp
  calibrate/writer.cpp
  calibrate/lammps_dump.cpp
  dem/conditions.cpp
  dem/bed.cpp
  dem/cell_grid.cpp
  dem/wind.cpp
  dem/surface.cpp
  dem/forces.cpp
  dem/integrate.cpp
  dem/neighbour_lists.cpp
  dem/slab.cpp
  dem/simulation.cpp
  dem/simulation_state.cpp
  dem/run.cpp
  dem/run_outputs.cpp
  dem/analyzers.cpp
  dem/transport_load.cpp
  dem/impact.cpp
  dem/mode_growth.cpp
  dem/mode_csv.cpp
  dem/lammps_data.cpp
)
target_include_directories(ripples
  PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/generated
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(netCDF REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(hwy 1.0 REQUIRED)
# The automaton's staged loop again for AVX2 (no FMA: it rounds like the baseline), chosen at run
# time (src/splash/automaton_stage.cpp), with its landing search in Highway vectors
# (src/splash/landing_simd.cpp: AVX-512 and AVX2 builds of one source); not needed when the whole
# build targets this machine.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT RIPPLES_NATIVE)
  target_sources(ripples PRIVATE splash/automaton_stage_avx2.cpp splash/landing_simd.cpp)
  set_source_files_properties(splash/automaton_stage_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma;-ffp-contract=off")
  set_source_files_properties(splash/landing_simd.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-Wno-maybe-uninitialized")
  set_source_files_properties(splash/automaton_stage.cpp PROPERTIES COMPILE_DEFINITIONS RIPPLES_HAVE_AVX2_STAGE)
endif()
# The DEM's time step for SIMD vectors (src/dem/step_kernel_simd.cpp for the plane,
# slab_kernel_simd.cpp for the slab's forces; Highway: AVX-512 and AVX2 builds of one source, chosen
# at run time) without FMA contraction, so that it rounds like the portable loops; GCC 12 warns
# falsely about the undefined vectors inside its own AVX-512 intrinsics' headers.
target_sources(ripples PRIVATE dem/step_kernel_simd.cpp dem/slab_kernel_simd.cpp simd_isa.cpp)
set_source_files_properties(dem/step_kernel_simd.cpp dem/slab_kernel_simd.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-Wno-maybe-uninitialized")
target_link_libraries(ripples PUBLIC GSL::gsl PRIVATE hwy::hwy tomlplusplus::tomlplusplus PkgConfig::FFTW3 netCDF::netcdf Eigen3::Eigen nlohmann_json::nlohmann_json ripples_warnings)
set_target_properties(ripples PROPERTIES OUTPUT_NAME ripples)

add_executable(ripples_cli
  cli/main.cpp
  cli/dispersion_command.cpp
  cli/sweep_command.cpp
  cli/splash_command.cpp
  cli/calibrate_command.cpp
  cli/dem_command.cpp
  cli/impact_command.cpp
  cli/growth_command.cpp
  cli/cli_util.cpp
)
target_compile_definitions(ripples_cli PRIVATE RIPPLES_PLOT_DIR="${PROJECT_SOURCE_DIR}/python")
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
target_link_libraries(ripples PUBLIC Threads::Threads PRIVATE OpenMP::OpenMP_CXX)
target_link_libraries(ripples_cli PRIVATE ripples CLI11::CLI11 ripples_warnings)
set_target_properties(ripples_cli PROPERTIES OUTPUT_NAME ripples RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# The sweep over MPI ranks, when OpenMPI (or another MPI) is installed.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  add_executable(ripples_mpi cli/ripples_mpi.cpp cli/sweep_command.cpp cli/dem_command.cpp cli/cli_util.cpp)
  target_link_libraries(ripples_mpi PRIVATE ripples CLI11::CLI11 MPI::MPI_CXX ripples_warnings)
  target_compile_definitions(ripples_mpi PRIVATE RIPPLES_PLOT_DIR="${PROJECT_SOURCE_DIR}/python")
  set_target_properties(ripples_mpi PROPERTIES OUTPUT_NAME ripples-mpi RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  # `ripples-mpi dem --engine lammps` (include/ripples/dem/lammps_engine.hpp), where liblammps-dev is
  # installed (scripts/install-deps.sh --with-lammps).
  find_package(LAMMPS CONFIG QUIET GLOBAL)  # global: tests/ links it too
  if(LAMMPS_FOUND)
    add_library(ripples_lammps STATIC dem/lammps/engine.cpp dem/lammps/coupling.cpp dem/lammps/state.cpp)
    target_link_libraries(ripples_lammps PUBLIC ripples MPI::MPI_CXX PRIVATE LAMMPS::lammps ripples_warnings)
    target_link_libraries(ripples_mpi PRIVATE ripples_lammps)
    target_compile_definitions(ripples_mpi PRIVATE RIPPLES_HAVE_LAMMPS)
    message(STATUS "ripples-mpi: the LAMMPS engine (LAMMPS ${LAMMPS_VERSION})")
  endif()
endif()

# `cmake --install`: the CLI and the plotting package it starts (found in ../share/ripples/python
# next to the installed binary, so an installed ripples does not need the source tree).
include(GNUInstallDirs)
install(TARGETS ripples_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET ripples_mpi)
  install(TARGETS ripples_mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/ripples_plot DESTINATION ${CMAKE_INSTALL_DATADIR}/ripples/python
        PATTERN __pycache__ EXCLUDE)
