// ep_benchmark: cost of the electrophysiology solvers on the Niederer slab (benchmarks.md §1).
//   build/benchmarks/ep_benchmark [--dx 0.2] [--dt 0.01] [--steps 200] [--pc hypre,gamg,jacobi] [--no-eikonal]
//   mpiexec -n 2 build/benchmarks/ep_benchmark ...
// Prints, per preconditioner, the monodomain wall time per step, per step and DOF, its split into the
// reaction (TTP06 Rush–Larsen at every node, one tight loop per model) and the diffusion (right-hand
// side, CG solve, scatters), the CG iterations per step; then, on rank 0 alone, the eikonal solve on
// the same mesh and the reaction-eikonal calcium transients of every node over 500 ms (shifted and,
// over a shorter window, per-node). Timing starts after the set-up (mesh, assembly, AMG set-up) and
// covers `steps` steps from t = 0 (the stimulus phase included). `--no-eikonal` skips the eikonal part
// (benchmarks/run_ep_fenicsx.sh compares the monodomain with FEniCSx). docs/models/electrophysiology.md §6.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "fom/ep/eikonal.hpp"
#include "fom/ep/ep_driver.hpp"
#include "fom/ep/ep_setup.hpp"
#include "fom/ep/monodomain.hpp"
#include "fom/ep/reaction_eikonal.hpp"
#include "fom/fe/petsc_handle.hpp"
#include "fom/mesh/mesh.hpp"

using namespace heartemu;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  fe::PetscSession petsc(&argc, &argv);
  double dx = 0.2, dt = 0.01;
  long steps = 200;
  std::string pcs = "hypre,gamg,jacobi";
  bool eikonal = true;
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--no-eikonal")) eikonal = false;
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--dx")) dx = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--dt")) dt = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--steps")) steps = std::atol(argv[++i]);
    else if (!std::strcmp(argv[i], "--pc")) pcs = argv[++i];
  }
  const MPI_Comm comm = PETSC_COMM_WORLD;
  const int rank = fe::comm_rank(comm), size = fe::comm_size(comm);
  const ep::EpCase c = ep::load_ep_case(HEARTEMU_SOURCE_DIR "/cases/benchmarks/niederer2011.toml",
                                        {"mesh.h=" + std::to_string(dx), "ep.dt=" + std::to_string(dt)});
  const mesh::TetMesh serial = mesh::build_serial_mesh(c.mesh, "");
  const mesh::Mesh m = mesh::Mesh::create(comm, serial, c.mesh.distribution);
  const ep::SerialTissue tissue = ep::build_serial_tissue(serial, c.ep, {});
  fe::FunctionSpace space(m.dm(), 1, 1, "V");
  const ep::NodeMap map = ep::build_node_map(m, space, serial);
  std::vector<std::array<double, 9>> D(space.n_cells());
  std::vector<char> active(space.n_cells());
  for (PetscInt i = 0; i < space.n_cells(); ++i) {
    D[i] = tissue.cell_diffusivity[map.cell_serial[i]];
    active[i] = tissue.cell_active[map.cell_serial[i]];
  }
  std::vector<ep::IonicKind> kinds(map.n_nodes());
  for (std::size_t i = 0; i < kinds.size(); ++i) kinds[i] = tissue.vertex_kind[map.vertices[i][0]];
  const auto member = ep::site_membership(map, serial, c.ep);
  if (rank == 0)
    std::printf("ep_benchmark: Niederer slab dx %.2f mm, dt %.3f ms, %zu vertices, %zu cells, %d rank(s), %ld steps\n",
                dx, dt, serial.n_vertices(), serial.n_cells(), size, steps);
  if (rank == 0)
    std::printf("%-8s %10s %12s %12s %14s %14s %10s\n", "pc", "setup s", "ms/step", "ns/dof/step",
                "reaction ms", "diffusion ms", "its/step");
  for (const auto& pc : split(pcs)) {
    ep::MonodomainOptions o;
    o.dt = dt;
    o.pc_type = pc;
    o.rtol = c.ep.rtol;
    const double t0 = now();
    ep::Monodomain solver(space, D, active, kinds, o);
    std::vector<char> all(space.n_cells(), 0);
    for (PetscInt ci = 0; ci < space.n_cells(); ++ci) {
      bool a = true;
      for (int j = 0; j < 4; ++j) a = a && member[0][space.local_dofs(ci)[j]];
      all[ci] = a;
    }
    fe::Vector unit = solver.cell_source(all);
    fe::Vector load;
    HEARTEMU_PETSC(VecDuplicate(unit, load.out()));
    const double setup = now() - t0;
    std::vector<double> s(map.n_nodes(), 0.0);
    MPI_Barrier(comm);
    const double t1 = now();
    for (long k = 0; k < steps; ++k) {
      const bool on = k * dt < c.ep.sites[0].duration;
      HEARTEMU_PETSC(VecCopy(unit, load));
      HEARTEMU_PETSC(VecScale(load, c.ep.sites[0].current / (c.ep.chi * c.ep.Cm)));
      solver.step(s, on ? load.get() : nullptr);
    }
    MPI_Barrier(comm);
    const double wall = now() - t1;
    double reaction = solver.statistics().seconds_reaction, diffusion = solver.statistics().seconds_solve;
    double r_max = 0, d_max = 0;
    MPI_Reduce(&reaction, &r_max, 1, MPI_DOUBLE, MPI_MAX, 0, comm);
    MPI_Reduce(&diffusion, &d_max, 1, MPI_DOUBLE, MPI_MAX, 0, comm);
    const double dofs = static_cast<double>(solver.n_global_dofs());
    if (rank == 0)
      std::printf("%-8s %10.2f %12.3f %12.1f %14.3f %14.3f %10.2f\n", solver.preconditioner().c_str(), setup,
                  1e3 * wall / steps, 1e9 * wall / steps / dofs, 1e3 * r_max / steps, 1e3 * d_max / steps,
                  double(solver.statistics().krylov_iterations) / steps);
  }
  if (rank == 0 && eikonal) {
    // Eikonal on the same mesh (serial), from the stimulus cube, default velocities (the cost hardly
    // depends on them).
    ep::EikonalSolver eik(serial, tissue.cell_velocity, tissue.cell_active);
    std::vector<ep::EikonalSource> sources;
    for (std::size_t v = 0; v < serial.n_vertices(); ++v) {
      const double x = serial.coordinates[3 * v] * 1e3, y = serial.coordinates[3 * v + 1] * 1e3,
                   z = serial.coordinates[3 * v + 2] * 1e3;
      if (x <= 1.5 + 1e-9 && y <= 1.5 + 1e-9 && z <= 1.5 + 1e-9) sources.push_back({static_cast<std::int64_t>(v), 0.0});
    }
    double t0 = now();
    ep::EikonalStatistics st;
    const auto T = eik.solve(sources, 1e-10, &st);
    const double t_eik = now() - t0;
    std::printf("eikonal (FIM): %.3f s for %zu vertices (%.2f local solves per vertex)\n", t_eik, T.size(),
                double(st.local_solves) / T.size());
    ep::ReactionEikonalOptions ro;
    ro.dt = dt;
    ro.t_end = 500.0;
    std::vector<ep::IonicKind> vk(serial.n_vertices(), ep::IonicKind::ttp06_epi);
    t0 = now();
    const auto ca = ep::reaction_eikonal(vk, T, ro);
    const double t_shift = now() - t0;
    std::printf("reaction-eikonal shifted: %.3f s for %zu nodes x %zu samples (500 ms)\n", t_shift, ca.n_nodes,
                ca.n_samples);
    ro.mode = "per_node";
    ro.t_end = 20.0;
    t0 = now();
    ep::reaction_eikonal(vk, T, ro);
    const double t_node = now() - t0;
    const double per_node_step = t_node / (serial.n_vertices() * (ro.t_end / dt));
    std::printf("reaction-eikonal per node: %.3f s for 20 ms (%.1f ns per node and step; 500 ms would take %.0f s)\n",
                t_node, 1e9 * per_node_step, per_node_step * serial.n_vertices() * 500.0 / dt);
  }
  return 0;
}
