#!/usr/bin/python3
"""The Niederer 2011 slab in FEniCSx (DOLFINx 0.5, Debian python3-dolfinx) with heartemu's splitting.

Side-by-side benchmark of heartemu's monodomain (fom/ep/monodomain.hpp, benchmarks/ep_benchmark.cpp):
the same problem (cases/benchmarks/niederer2011.toml) and the same discretisation, written for the
benchmark:

  slab 20 x 7 x 3 mm, structured grid of spacing dx, six tetrahedra per cube along the main diagonal
  (dolfinx create_box, the same split as heartemu's structured_box), P1;
  D = sigma/(chi C_m), sigma_k = sigma_i,k sigma_e,k / (sigma_i,k + sigma_e,k), fibres along x,
  sigma_i = (0.17, 0.019, 0.019), sigma_e = (0.62, 0.24, 0.24) S/m, chi = 140 /mm, C_m = 0.01 uF/mm^2;
  stimulus 50 uA/mm^3 for 2 ms as the PDE source int_S s phi_i over the cells with all vertices in
  [0, 1.5]^3 mm (heartemu's ep.stimulus.kind = cells);
  IMEX BDF1 with ionic-current interpolation (ICI):  (M + dt K) V^{n+1} = M (V^n + dt f^n) + dt b_stim,
  f^n = -I_ion(y^n) from one Rush-Larsen step of TTP06 epi at every node (ttp06_numpy.py, the same
  equations and initial state as fom/cell/ttp06.cpp, vectorised with numpy over the local dofs);
  consistent mass; PETSc CG + hypre BoomerAMG, rtol 1e-9, warm start from V^n, options prefix ep_.
  Activation time: first upward crossing of 0 mV, linear in time inside the step.

Usage:
  /usr/bin/python3 benchmarks/fenicsx/monodomain_slab.py --dx 0.2 --dt 0.01 --steps 100
  /usr/bin/python3 benchmarks/fenicsx/monodomain_slab.py --dx 0.5 --dt 0.05 --t-end 70   # AT_P1..P9
  mpirun -n 2 /usr/bin/python3 benchmarks/fenicsx/monodomain_slab.py ...
Prints the set-up time, ms per step (reaction and diffusion split), CG iterations per step, and the
activation times of the benchmark points P1 ... P9 that activated within the run.
"""
import argparse
import os
import sys
import time

import numpy as np
from mpi4py import MPI
from petsc4py import PETSc

import dolfinx
import dolfinx.fem.petsc
import ufl

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ttp06_numpy as ttp06  # noqa: E402

LX, LY, LZ = 20.0, 7.0, 3.0            # mm
CHI, CM = 140.0, 0.01                  # 1/mm, uF/mm^2
SIGMA_I = (0.17, 0.019, 0.019)         # S/m = mS/mm
SIGMA_E = (0.62, 0.24, 0.24)
STIM_CURRENT, STIM_DURATION, STIM_EDGE = 50.0, 2.0, 1.5   # uA/mm^3, ms, mm


def niederer_points():
    return [(0, 0, 0), (0, LY, 0), (LX, 0, 0), (LX, LY, 0), (0, 0, LZ), (0, LY, LZ), (LX, 0, LZ), (LX, LY, LZ),
            (0.5 * LX, 0.5 * LY, 0.5 * LZ)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dx", type=float, default=0.2, help="grid spacing [mm]")
    ap.add_argument("--dt", type=float, default=0.01, help="time step [ms]")
    ap.add_argument("--steps", type=int, default=0, help="number of steps (0: run to --t-end)")
    ap.add_argument("--t-end", type=float, default=70.0, help="end time when --steps is 0 [ms]")
    ap.add_argument("--stop-after-activation", type=float, default=2.0,
                    help="with --steps 0: stop this long after every node activated [ms] (<0: never)")
    args = ap.parse_args()
    comm = MPI.COMM_WORLD
    rank = comm.rank
    dt = args.dt
    n = [int(round(L / args.dx)) for L in (LX, LY, LZ)]

    t_setup = time.perf_counter()
    domain = dolfinx.mesh.create_box(comm, [np.zeros(3), np.array([LX, LY, LZ])], n,
                                     dolfinx.mesh.CellType.tetrahedron)
    V = dolfinx.fem.FunctionSpace(domain, ("CG", 1))
    imap = V.dofmap.index_map
    n_owned, n_local, n_global = imap.size_local, imap.size_local + imap.num_ghosts, imap.size_global

    sigma = [si * se / (si + se) for si, se in zip(SIGMA_I, SIGMA_E)]
    Dm = ufl.as_matrix([[sigma[0] / (CHI * CM), 0, 0], [0, sigma[1] / (CHI * CM), 0],
                        [0, 0, sigma[2] / (CHI * CM)]])   # mm^2/ms, fibres along x
    u, w = ufl.TrialFunction(V), ufl.TestFunction(V)
    dtc = dolfinx.fem.Constant(domain, PETSc.ScalarType(dt))
    a_form = dolfinx.fem.form(u * w * ufl.dx + dtc * ufl.inner(Dm * ufl.grad(u), ufl.grad(w)) * ufl.dx)
    m_form = dolfinx.fem.form(u * w * ufl.dx)
    # Stimulated cells: all four vertices in [0, 1.5]^3 mm.
    tdim = domain.topology.dim
    stim_cells = dolfinx.mesh.locate_entities(
        domain, tdim, lambda x: np.logical_and.reduce([x[k] <= STIM_EDGE + 1e-9 for k in range(3)]))
    Q = dolfinx.fem.FunctionSpace(domain, ("DG", 0))
    indicator = dolfinx.fem.Function(Q)
    indicator.x.array[:] = 0.0
    indicator.x.array[stim_cells] = 1.0
    b_form = dolfinx.fem.form(indicator * w * ufl.dx)

    A = dolfinx.fem.petsc.assemble_matrix(a_form)
    A.assemble()
    A.setOption(PETSc.Mat.Option.SYMMETRIC, True)
    Mm = dolfinx.fem.petsc.assemble_matrix(m_form)
    Mm.assemble()
    b_stim = dolfinx.fem.petsc.assemble_vector(b_form)
    b_stim.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
    b_stim.scale(STIM_CURRENT / (CHI * CM))   # int_S s phi_i, s in mV/ms

    ksp = PETSc.KSP().create(comm)
    ksp.setOperators(A)
    ksp.setType("cg")
    ksp.getPC().setType("hypre")
    ksp.getPC().setHYPREType("boomeramg")
    ksp.setTolerances(rtol=1e-9, atol=1e-50, max_it=10000)
    ksp.setInitialGuessNonzero(True)
    ksp.setOptionsPrefix("ep_")
    ksp.setFromOptions()
    ksp.setUp()

    vh = dolfinx.fem.Function(V)        # V^n (owned and ghost dofs)
    wv = dolfinx.fem.Function(V)        # V^n + dt f^n
    rhs = vh.vector.duplicate()
    y = ttp06.initial_state(n_local)    # ionic states at every local dof (ghosts advanced redundantly)
    vh.x.array[:] = y[ttp06.V]
    at = np.full(n_local, np.inf)
    comm.Barrier()
    t_setup = time.perf_counter() - t_setup

    total_steps = args.steps if args.steps > 0 else int(round(args.t_end / dt))
    t_reaction = t_diffusion = 0.0
    its = 0
    all_at = np.inf
    steps_done = 0
    comm.Barrier()
    t_loop = time.perf_counter()
    for k in range(total_steps):
        t_old = k * dt
        t0 = time.perf_counter()
        v_old = vh.x.array.copy()
        y[ttp06.V] = v_old
        ttp06.rush_larsen_step(y, dt)
        f = (y[ttp06.V] - v_old) / dt
        wv.x.array[:] = v_old + dt * f
        t1 = time.perf_counter()
        Mm.mult(wv.vector, rhs)
        if t_old < STIM_DURATION - 1e-12:
            rhs.axpy(dt, b_stim)
        ksp.solve(rhs, vh.vector)
        if ksp.getConvergedReason() < 0:
            raise RuntimeError(f"CG did not converge at t = {t_old} ms")
        its += ksp.getIterationNumber()
        vh.x.scatter_forward()
        t2 = time.perf_counter()
        t_reaction += t1 - t0
        t_diffusion += t2 - t1
        v_new = vh.x.array
        cross = np.isinf(at) & (v_old < 0.0) & (v_new >= 0.0)
        at[cross] = t_old + dt * (0.0 - v_old[cross]) / (v_new[cross] - v_old[cross])
        steps_done = k + 1
        if args.steps == 0 and args.stop_after_activation >= 0.0 and (k + 1) % 100 == 0:
            done = comm.allreduce(int(np.isinf(at[:n_owned]).sum()), op=MPI.SUM) == 0
            if done and not np.isfinite(all_at):
                all_at = (k + 1) * dt
            if np.isfinite(all_at) and (k + 1) * dt >= all_at + args.stop_after_activation:
                break
    comm.Barrier()
    wall = time.perf_counter() - t_loop
    t_reaction = comm.allreduce(t_reaction, op=MPI.MAX)
    t_diffusion = comm.allreduce(t_diffusion, op=MPI.MAX)

    # Activation times at the benchmark points: the nearest dof, ties broken towards the smallest
    # (z, y, x) as heartemu's nearest_vertex does in its serial (x fastest) vertex order.
    x = V.tabulate_dof_coordinates()[:n_owned]
    at_points = []
    for p in niederer_points():
        best = (np.inf, 0.0, 0.0, 0.0, np.inf)
        if n_owned:
            d = np.round(np.linalg.norm(x - np.array(p), axis=1), 9)
            tied = np.flatnonzero(d == d.min())
            i = tied[np.lexsort((x[tied, 0], x[tied, 1], x[tied, 2]))[0]]
            best = (d[i], x[i, 2], x[i, 1], x[i, 0], at[i])
        at_points.append(min(comm.allgather(best))[4])
    if rank == 0:
        print(f"fenicsx monodomain_slab: dolfinx {dolfinx.__version__}, dx {args.dx:g} mm, dt {dt:g} ms, "
              f"{n_global} dofs, {domain.topology.index_map(tdim).size_global} cells, {comm.size} rank(s), "
              f"{steps_done} steps")
        print(f"setup_s {t_setup:.2f}")
        print(f"ms_per_step {1e3 * wall / steps_done:.3f}")
        print(f"ns_per_dof_step {1e9 * wall / steps_done / n_global:.1f}")
        print(f"reaction_ms_per_step {1e3 * t_reaction / steps_done:.3f}")
        print(f"diffusion_ms_per_step {1e3 * t_diffusion / steps_done:.3f}")
        print(f"cg_its_per_step {its / steps_done:.2f}")
        print("AT " + " ".join(f"P{i + 1}={t:.3f}" if np.isfinite(t) else f"P{i + 1}=none"
                               for i, t in enumerate(at_points)))


if __name__ == "__main__":
    main()
