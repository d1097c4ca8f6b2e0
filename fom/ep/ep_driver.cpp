#include "fom/ep/ep_driver.hpp"

#include <hdf5.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <set>

#include "core/errors.hpp"
#include "core/hemodynamic_biomarkers.hpp"
#include "core/run_output.hpp"
#include "core/text_format.hpp"
#include "fom/ep/eikonal.hpp"
#include "fom/ep/ep_pictures.hpp"
#include "fom/ep/ep_setup.hpp"
#include "fom/ep/monodomain.hpp"
#include "fom/fe/petsc_handle.hpp"
#include "fom/mesh/mesh.hpp"
#include "fom/mesh/mesh_output.hpp"
#include "fom/mesh/surface_picture.hpp"

namespace heartemu::ep {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void broadcast(MPI_Comm comm, std::vector<double>& v) {
  long long n = static_cast<long long>(v.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, comm);
  v.resize(static_cast<std::size_t>(n));
  if (n) MPI_Bcast(v.data(), static_cast<int>(n), MPI_DOUBLE, 0, comm);
}

/// Fibre, sheet and transmural depth per serial vertex from the case's fibre method (all ranks).
VertexFibres vertex_fibres(const mesh::Mesh& m, const EpCase& c) {
  VertexFibres out;
  if (c.fibres.method == "none") return out;
  fibers::FiberField field = [&]() {
    try {
      return fibers::compute_fibers(m, c.fibres, c.mesh.kind == "land_lv" ? &c.mesh.shape.lv : nullptr);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("fibers: ") + e.what());
    }
  }();
  out.fiber = mesh::gather_vertex_field(m, field.space, field.fiber, "f").values;
  out.sheet = mesh::gather_vertex_field(m, field.space, field.sheet, "s").values;
  out.depth = mesh::gather_vertex_field(m, field.scalar_space, field.transmural, "d").values;
  broadcast(m.comm(), out.fiber);
  broadcast(m.comm(), out.sheet);
  broadcast(m.comm(), out.depth);
  return out;
}

/// Eikonal sources: the serial vertices of every firing site at the site's onset.
std::vector<EikonalSource> eikonal_sources(const mesh::TetMesh& serial, const EpParameters& p,
                                           const SerialTissue& tissue) {
  NodeMap map;
  map.vertices.resize(serial.n_vertices());
  map.x.resize(serial.n_vertices());
  for (std::size_t v = 0; v < serial.n_vertices(); ++v) {
    map.vertices[v] = {static_cast<std::int64_t>(v), static_cast<std::int64_t>(v)};
    for (int k = 0; k < 3; ++k) map.x[v][k] = serial.coordinates[3 * v + k] * 1e3;
  }
  const auto member = site_membership(map, serial, p);
  std::vector<EikonalSource> sources;
  for (std::size_t k = 0; k < p.sites.size(); ++k) {
    if (!site_fires(p.sites[k], p)) continue;
    for (std::size_t v = 0; v < serial.n_vertices(); ++v)
      if (member[k][v] && tissue.vertex_kind[v] != IonicKind::none)
        sources.push_back({static_cast<std::int64_t>(v), p.sites[k].time});
  }
  return sources;
}

void write_calcium_h5(const std::string& path, const CalciumTransients& ca) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error("cannot create " + path);
  auto write = [&](const char* name, const std::vector<double>& data, hsize_t rows, hsize_t cols) {
    const hsize_t dims[2] = {rows, cols};
    const hid_t space = H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr);
    const hid_t set = H5Dcreate2(file, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
    H5Dclose(set);
    H5Sclose(space);
  };
  std::vector<double> t(ca.n_samples);
  for (std::size_t k = 0; k < ca.n_samples; ++k) t[k] = k * ca.interval;
  write("/time", t, ca.n_samples, 1);
  write("/calcium", ca.calcium, ca.n_samples, ca.n_nodes);
  write("/potential", ca.potential, ca.n_samples, ca.n_nodes);
  H5Fclose(file);
}

std::string region_name(const mesh::TetMesh& m, int tag) {
  const auto it = m.regions.find(tag);
  return it == m.regions.end() ? std::to_string(tag) : it->second;
}

}  // namespace

std::vector<std::array<double, 3>> niederer_points(double Lx, double Ly, double Lz) {
  return {{0, 0, 0}, {0, Ly, 0}, {Lx, 0, 0}, {Lx, Ly, 0}, {0, 0, Lz}, {0, Ly, Lz}, {Lx, 0, Lz}, {Lx, Ly, Lz},
          {0.5 * Lx, 0.5 * Ly, 0.5 * Lz}};
}

std::int64_t nearest_vertex(const mesh::TetMesh& m, const std::array<double, 3>& x) {
  std::int64_t best = -1;
  double d_best = kInf;
  for (std::size_t v = 0; v < m.n_vertices(); ++v) {
    double d = 0.0;
    for (int k = 0; k < 3; ++k) d += std::pow(m.coordinates[3 * v + k] * 1e3 - x[k], 2);
    if (d < d_best) {
      d_best = d;
      best = static_cast<std::int64_t>(v);
    }
  }
  return best;
}

void declare_ep_case(const RawCase& raw, ParameterRegistry& registry) {
  DeclaringBinder declare(registry);
  EpCase c;
  mesh::bind_mesh_parameters(declare, raw, c.mesh);
  fibers::bind_fiber_parameters(declare, c.fibres);
  bind_ep_parameters(declare, raw, c.ep);
}

EpCase read_ep_case(const RawCase& raw, const ParameterValues& values) {
  EpCase c;
  ReadingBinder read(values);
  mesh::bind_mesh_parameters(read, raw, c.mesh);
  fibers::bind_fiber_parameters(read, c.fibres);
  bind_ep_parameters(read, raw, c.ep);
  c.case_directory = raw.path.empty() ? std::string() : std::filesystem::path(raw.path).parent_path().string();
  return c;
}

EpCase load_ep_case(const std::string& path, const std::vector<std::string>& overrides) {
  RawCase raw = load_case_file(path);
  for (const auto& o : overrides) raw.apply_override(o);
  ParameterRegistry registry;
  declare_ep_case(raw, registry);
  return read_ep_case(raw, resolve_case(raw, registry));
}

EpResult simulate_ep(const EpCase& c, MPI_Comm comm, ProgressLine* progress, const mesh::TetMesh* serial) {
  const auto wall0 = std::chrono::steady_clock::now();
  const EpParameters& p = c.ep;
  const int rank = fe::comm_rank(comm);
  EpResult r;
  r.serial = serial ? *serial : mesh::build_serial_mesh(c.mesh, c.case_directory);
  try {
    mesh::validate(r.serial);
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("mesh: ") + e.what());
  }
  const mesh::Mesh m = mesh::Mesh::create(comm, r.serial, c.mesh.distribution);
  const VertexFibres fibres = vertex_fibres(m, c);
  const SerialTissue tissue = build_serial_tissue(r.serial, p, fibres);
  r.vertex_kind = tissue.vertex_kind;
  r.statistics["vertices"] = static_cast<double>(r.serial.n_vertices());
  r.statistics["cells"] = static_cast<double>(r.serial.n_cells());
  r.statistics["ranks"] = fe::comm_size(comm);
  r.statistics["seconds_setup"] = seconds_since(wall0);

  if (p.method != "monodomain") {
    const auto t0 = std::chrono::steady_clock::now();
    EikonalSolver solver(r.serial, tissue.cell_velocity, tissue.cell_active);
    const auto sources = eikonal_sources(r.serial, p, tissue);
    if (sources.empty()) throw InputError("ep.sites: no firing site touches a conductive node");
    EikonalStatistics st;
    std::vector<double> T = solver.solve(sources, 1e-10, &st);
    r.statistics["seconds_eikonal"] = seconds_since(t0);
    r.statistics["eikonal_local_solves"] = static_cast<double>(st.local_solves);
    for (std::size_t v = 0; v < T.size(); ++v)
      if (tissue.vertex_kind[v] == IonicKind::none) T[v] = kInf;
    if (rank == 0) {
      r.activation_time = T;
      double t_max = 0.0;
      for (double t : T)
        if (std::isfinite(t)) t_max = std::max(t_max, t);
      r.t_final = t_max;
      r.potential.assign(T.size(), 0.0);
      if (p.method == "reaction_eikonal") {
        const auto t1 = std::chrono::steady_clock::now();
        ReactionEikonalOptions o;
        o.dt = p.dt;
        o.t_end = p.re_t_end;
        o.interval = p.calcium_interval;
        o.stimulus_duration = p.re_stimulus_duration;
        o.mode = p.re_mode;
        r.calcium = reaction_eikonal(tissue.vertex_kind, T, o);
        r.statistics["seconds_reaction_eikonal"] = seconds_since(t1);
        r.t_final = p.re_t_end;
        const std::size_t last = r.calcium.n_samples - 1;
        for (std::size_t v = 0; v < T.size(); ++v) r.potential[v] = r.calcium.potential[last * T.size() + v];
        std::vector<double> t, ca_mean, ca_max;
        for (std::size_t k = 0; k < r.calcium.n_samples; ++k) {
          double sum = 0, mx = 0;
          std::size_t n = 0;
          for (std::size_t v = 0; v < T.size(); ++v) {
            if (tissue.vertex_kind[v] == IonicKind::none) continue;
            sum += r.calcium.at(k, v);
            mx = std::max(mx, r.calcium.at(k, v));
            ++n;
          }
          t.push_back(k * r.calcium.interval);
          ca_mean.push_back(n ? sum / n : 0.0);
          ca_max.push_back(mx);
        }
        r.series.add("t", t);
        r.series.add("Ca_mean", ca_mean);
        r.series.add("Ca_max", ca_max);
      } else {
        // Activated fraction against time.
        std::vector<double> sorted;
        for (double t : T)
          if (std::isfinite(t)) sorted.push_back(t);
        std::sort(sorted.begin(), sorted.end());
        std::vector<double> t, fraction;
        for (double s = 0.0; s <= t_max + p.output_interval; s += p.output_interval) {
          t.push_back(s);
          fraction.push_back(sorted.empty() ? 0.0
                                            : double(std::upper_bound(sorted.begin(), sorted.end(), s) -
                                                     sorted.begin()) / double(sorted.size()));
        }
        r.series.add("t", t);
        r.series.add("activated_fraction", fraction);
      }
    }
    r.statistics["seconds_total"] = seconds_since(wall0);
    return r;
  }

  // Monodomain.
  fe::FunctionSpace space(m.dm(), p.degree, 1, "V");
  const NodeMap map = build_node_map(m, space, r.serial);
  std::vector<std::array<double, 9>> cell_D(space.n_cells());
  std::vector<char> cell_active(space.n_cells());
  for (PetscInt i = 0; i < space.n_cells(); ++i) {
    cell_D[i] = tissue.cell_diffusivity[map.cell_serial[i]];
    cell_active[i] = tissue.cell_active[map.cell_serial[i]];
  }
  std::vector<IonicKind> node_kind(map.n_nodes());
  for (std::size_t i = 0; i < map.n_nodes(); ++i) {
    const IonicKind a = tissue.vertex_kind[map.vertices[i][0]], b = tissue.vertex_kind[map.vertices[i][1]];
    node_kind[i] = a != IonicKind::none ? a : b;
  }
  MonodomainOptions o;
  o.dt = p.dt;
  o.bdf_order = p.time_scheme == "bdf2" ? 2 : 1;
  o.svi = p.ionic_coupling == "svi";
  o.mass_lumping = p.mass_lumping;
  o.ksp_type = p.ksp_type;
  o.pc_type = p.pc_type;
  o.rtol = p.rtol;
  o.activation_threshold = p.activation_threshold;
  Monodomain solver(space, cell_D, cell_active, node_kind, o);
  const auto membership = site_membership(map, r.serial, p);
  std::vector<double> s(map.n_nodes(), 0.0);
  // PDE sources: per site the unit load on its cells (all nodes inside; any node inside when a site
  // is smaller than a cell).
  const bool cell_stimulus = p.stimulus_kind == "cells";
  std::vector<fe::Vector> site_load;
  fe::Vector load;
  if (cell_stimulus) {
    load = space.create_global_vector();
    for (std::size_t k = 0; k < p.sites.size(); ++k) {
      std::vector<char> all(space.n_cells(), 0), any(space.n_cells(), 0);
      long long n_all = 0, g_all = 0;
      for (PetscInt cidx = 0; cidx < space.n_cells(); ++cidx) {
        const PetscInt* nodes = space.local_dofs(cidx);
        bool a = true, b = false;
        for (int j = 0; j < space.nodes_per_cell(); ++j) {
          a = a && membership[k][nodes[j]];
          b = b || membership[k][nodes[j]];
        }
        all[cidx] = a;
        any[cidx] = b;
        n_all += a && space.owned_cell(cidx);
      }
      MPI_Allreduce(&n_all, &g_all, 1, MPI_LONG_LONG, MPI_SUM, comm);
      site_load.push_back(solver.cell_source(g_all > 0 ? all : any));
    }
  }

  // Probes (slab points) for the series: the local copy of the nearest vertex, reduced with MAX.
  std::vector<std::pair<std::string, std::int64_t>> probes;
  if (c.mesh.kind == "niederer_slab") {
    const auto pts = niederer_points(c.mesh.slab_Lx, c.mesh.slab_Ly, c.mesh.slab_Lz);
    for (int k : {0, 7, 8}) probes.push_back({"V_P" + std::to_string(k + 1), nearest_vertex(r.serial, pts[k])});
  }
  std::vector<long> probe_node(probes.size(), -1);
  for (std::size_t i = 0; i < map.n_nodes(); ++i)
    for (std::size_t k = 0; k < probes.size(); ++k)
      if (map.vertices[i][0] == probes[k].second && map.vertices[i][1] == probes[k].second) probe_node[k] = long(i);
  std::vector<char> owned_active(map.n_nodes());
  long long n_active_local = 0;
  for (std::size_t i = 0; i < map.n_nodes(); ++i) {
    owned_active[i] = map.owned[i] && node_kind[i] != IonicKind::none;
    n_active_local += owned_active[i];
  }
  long long n_active = 0;
  MPI_Allreduce(&n_active_local, &n_active, 1, MPI_LONG_LONG, MPI_SUM, comm);

  std::vector<double> st, sv_mean, sv_max, sfrac;
  std::vector<std::vector<double>> sprobe(probes.size());
  const long long n_steps = std::llround(p.t_end / p.dt);
  const long long sample_every = std::max(1LL, std::llround(p.output_interval / p.dt));
  double all_activated_at = kInf;
  auto sample = [&]() {
    double sum = 0.0, mx = -kInf;
    long long activated = 0;
    const auto& v = solver.potential();
    const auto& at = solver.activation_time();
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!owned_active[i]) continue;
      sum += v[i];
      mx = std::max(mx, v[i]);
      activated += std::isfinite(at[i]) ? 1 : 0;
    }
    double g_sum = 0, g_max = 0;
    long long g_act = 0;
    MPI_Allreduce(&sum, &g_sum, 1, MPI_DOUBLE, MPI_SUM, comm);
    MPI_Allreduce(&mx, &g_max, 1, MPI_DOUBLE, MPI_MAX, comm);
    MPI_Allreduce(&activated, &g_act, 1, MPI_LONG_LONG, MPI_SUM, comm);
    st.push_back(solver.time());
    sv_mean.push_back(n_active ? g_sum / n_active : 0.0);
    sv_max.push_back(g_max);
    sfrac.push_back(n_active ? double(g_act) / double(n_active) : 0.0);
    for (std::size_t k = 0; k < probes.size(); ++k) {
      double local = probe_node[k] >= 0 ? v[probe_node[k]] : -kInf, global = 0;
      MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, comm);
      sprobe[k].push_back(global);
    }
    return g_act == n_active;
  };
  sample();
  for (long long step = 0; step < n_steps; ++step) {
    applied_current(p, membership, step * p.dt, s);
    if (cell_stimulus) {
      HEARTEMU_PETSC(VecSet(load, 0.0));
      bool any = false;
      for (std::size_t k = 0; k < p.sites.size(); ++k) {
        const StimulusSite& site = p.sites[k];
        const double t = step * p.dt;
        if (!site_fires(site, p) || t < site.time - 1e-12 || t >= site.time + site.duration - 1e-12) continue;
        HEARTEMU_PETSC(VecAXPY(load, site.current / (p.chi * p.Cm), site_load[k]));
        any = true;
      }
      std::fill(s.begin(), s.end(), 0.0);
      solver.step(s, any ? load.get() : nullptr);
    } else {
      solver.step(s);
    }
    if ((step + 1) % sample_every == 0 || step + 1 == n_steps) {
      const bool all = sample();
      if (all && !std::isfinite(all_activated_at)) all_activated_at = solver.time();
      if (progress && rank == 0) progress->update("monodomain t = " + format_number(solver.time()) + " ms");
      if (p.stop_after_activation >= 0.0 && std::isfinite(all_activated_at) &&
          solver.time() >= all_activated_at + p.stop_after_activation)
        break;
    }
  }
  r.t_final = solver.time();
  // Gather the activation time and the potential in serial vertex order on rank 0.
  fe::Vector g = space.create_global_vector();
  solver.local_to_global(solver.activation_time(), g);
  mesh::MeshField at = mesh::gather_vertex_field(m, space, g, "activation_time");
  solver.potential_global(g);
  mesh::MeshField v = mesh::gather_vertex_field(m, space, g, "potential");
  if (rank == 0) {
    r.activation_time = std::move(at.values);
    r.potential = std::move(v.values);
    r.series.add("t", st);
    r.series.add("V_mean", sv_mean);
    r.series.add("V_max", sv_max);
    r.series.add("activated_fraction", sfrac);
    for (std::size_t k = 0; k < probes.size(); ++k) r.series.add(probes[k].first, sprobe[k]);
  }
  const MonodomainStatistics& ms = solver.statistics();
  r.statistics["dofs"] = static_cast<double>(solver.n_global_dofs());
  r.statistics["steps"] = static_cast<double>(ms.steps);
  r.statistics["krylov_iterations"] = static_cast<double>(ms.krylov_iterations);
  r.statistics["seconds_reaction"] = ms.seconds_reaction;
  r.statistics["seconds_diffusion"] = ms.seconds_solve;
  r.statistics["seconds_assembly"] = ms.seconds_assembly;
  r.statistics["seconds_total"] = seconds_since(wall0);
  r.statistics["seconds_per_step"] = ms.steps ? (ms.seconds_reaction + ms.seconds_solve) / ms.steps : 0.0;
  return r;
}

std::map<std::string, double> ep_biomarkers(const EpCase& c, const EpResult& r) {
  std::map<std::string, double> b;
  const auto& T = r.activation_time;
  if (T.empty()) return b;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto value = [&](double t) { return std::isfinite(t) ? t : nan; };
  if (c.mesh.kind == "niederer_slab") {
    const auto pts = niederer_points(c.mesh.slab_Lx, c.mesh.slab_Ly, c.mesh.slab_Lz);
    for (std::size_t k = 0; k < pts.size(); ++k)
      b["AT_P" + std::to_string(k + 1)] = value(T[nearest_vertex(r.serial, pts[k])]);
  }
  // Per conductive region: first and last activation, total activation time.
  std::map<int, std::pair<double, double>> range;
  const auto passive = split_list(c.ep.passive_regions);
  for (std::size_t cidx = 0; cidx < r.serial.n_cells(); ++cidx) {
    const int tag = r.serial.cell_region[cidx];
    if (std::find(passive.begin(), passive.end(), region_name(r.serial, tag)) != passive.end()) continue;
    for (int k = 0; k < 4; ++k) {
      const auto vtx = r.serial.tetrahedra[4 * cidx + k];
      if (r.vertex_kind[vtx] == IonicKind::none || !std::isfinite(T[vtx])) continue;
      auto& rg = range.try_emplace(tag, kInf, -kInf).first->second;
      rg.first = std::min(rg.first, T[vtx]);
      rg.second = std::max(rg.second, T[vtx]);
    }
  }
  double lo = kInf, hi = -kInf;
  for (const auto& [tag, rg] : range) {
    b["AT_total_" + region_name(r.serial, tag)] = rg.second - rg.first;
    if (range.size() > 1) b["AT_first_" + region_name(r.serial, tag)] = rg.first;
    lo = std::min(lo, rg.first);
    hi = std::max(hi, rg.second);
  }
  b["AT_first"] = value(lo);
  b["AT_last"] = value(hi);
  if (mesh::tag_of(r.serial.boundaries, "epi")) {
    const auto epi = boundary_vertices(r.serial, "epi");
    double mn = kInf, mx = -kInf, z_min = kInf, apex = nan;
    for (auto v : epi) {
      if (!std::isfinite(T[v])) continue;  // epicardium of a non-conductive region
      mn = std::min(mn, T[v]);
      mx = std::max(mx, T[v]);
      if (r.serial.coordinates[3 * v + 2] < z_min) {
        z_min = r.serial.coordinates[3 * v + 2];
        apex = T[v];
      }
    }
    b["AT_epi_apex"] = value(apex);
    b["AT_epi_min"] = value(mn);
    b["AT_epi_max"] = value(mx);
  }
  std::size_t activated = 0, conductive = 0;
  for (std::size_t v = 0; v < T.size(); ++v) {
    if (r.vertex_kind[v] == IonicKind::none) continue;
    ++conductive;
    activated += std::isfinite(T[v]) ? 1 : 0;
  }
  b["activated_fraction"] = conductive ? double(activated) / double(conductive) : 0.0;
  return b;
}

namespace {

RunOutput run_ep(const RawCase& raw, const ParameterValues& values, ProgressLine& progress) {
  RunOutput out;
  out.start_time = utc_now();
  out.kind = kEpCaseKind;
  out.case_path = raw.path.empty() ? std::string("<embedded case>") : raw.path;
  const EpCase c = read_ep_case(raw, values);
  fe::PetscSession petsc;
  EpResult r = simulate_ep(c, PETSC_COMM_WORLD, &progress);
  progress.finish();
  out.ranks = fe::comm_size(PETSC_COMM_WORLD);
  out.rank = fe::comm_rank(PETSC_COMM_WORLD);  // only rank 0 writes (PETSc may be finalised by then)
  if (out.rank != 0) {  // the result (activation times, series) is gathered on rank 0 alone
    out.end_time = utc_now();
    return out;
  }
  out.series = r.series;
  out.biomarkers = ep_biomarkers(c, r);
  out.solver_statistics = r.statistics;

  // Pictures and fields (rank 0; the writer of the output contract is serial).
  report::ReportPage& page = out.report;
  page.title = "Electrophysiology: " + c.ep.method + " on " + c.mesh.kind;
  char sub[256];
  std::snprintf(sub, sizeof sub, "%s, P%d, dt %g ms, %zu vertices, t_end %.4g ms", c.ep.ionic_model.c_str(),
                c.ep.degree, c.ep.dt, r.serial.n_vertices(), r.t_final);
  page.subtitle = sub;
  for (const auto& [k, v] : r.statistics) page.metadata.push_back({k, format_number(v)});
  for (const auto& [name, value] : out.biomarkers) page.biomarkers.push_back({name, biomarker_unit(name), value, {}});
  std::vector<double> at_plot = r.activation_time;
  IsochroneView view;
  view.spacing = 5.0;
  if (c.mesh.kind == "niederer_slab") {
    view.boundaries = {"z_max"};
    view.title = "activation isochrones on the top face z = Lz (every 5 ms)";
  } else if (mesh::tag_of(r.serial.boundaries, "epi")) {
    view.boundaries = {"epi"};
    view.axis_x = 0;
    view.axis_y = 2;
    view.keep_axis = 1;
    view.keep_below = 0.0;
    view.spacing = 1.0;
    double t_max = 0;
    for (double t : at_plot) if (std::isfinite(t)) t_max = std::max(t_max, t);
    if (t_max > 40) view.spacing = 5.0;
    view.title = "epicardial activation isochrones, y ≤ 0 half seen along y";
  } else {
    for (const auto& [tag, name] : r.serial.boundaries) view.boundaries.push_back(name);
    view.title = "activation isochrones on the boundary (projection on x-y)";
  }
  report::Section maps;
  maps.heading = "Activation map";
  maps.text = "Isochrones of the activation time (first upward crossing of " +
              format_number(c.ep.activation_threshold) + " mV); colour picture in fields/activation.svg, fields in "
              "fields/ep.xdmf.";
  maps.plots.push_back(isochrone_plot(r.serial, at_plot, view));
  if (r.series.has("t")) {
    report::Plot series;
    series.title = c.ep.method == "reaction_eikonal" ? "calcium transients" : "activation and potential";
    series.x_label = "t [ms]";
    for (const auto& name : r.series.names) {
      if (name == "t") continue;
      series.curves.push_back({name, r.series.column("t"), r.series.column(name)});
    }
    maps.plots.push_back(series);
  }
  page.sections.push_back(maps);
  page.notes.push_back("Units: ms, mV, mm; calcium µM. Model: docs/models/electrophysiology.md.");
  if (c.ep.output_fields) {
    auto keep = std::make_shared<std::pair<EpCase, EpResult>>(c, std::move(r));
    out.write_fields = [keep](const std::string& directory) { write_ep_fields(directory, keep->first, keep->second); };
  }
  out.end_time = utc_now();
  return out;
}

}  // namespace

/// Writes fields/ep.xdmf, fields/activation.svg and (if asked) fields/calcium.h5 of a result.
void write_ep_fields(const std::string& directory, const EpCase& c, const EpResult& r) {
  if (r.activation_time.empty()) return;
  std::filesystem::create_directories(directory);
  std::vector<mesh::MeshField> fields;
  mesh::MeshField at{"activation_time", 1, r.activation_time};
  for (double& t : at.values)
    if (!std::isfinite(t)) t = std::numeric_limits<double>::quiet_NaN();
  fields.push_back(at);
  fields.push_back({"potential", 1, r.potential});
  mesh::MeshField kind{"ionic_model", 1, {}};
  for (auto k : r.vertex_kind) kind.values.push_back(static_cast<double>(k));
  fields.push_back(kind);
  mesh::write_xdmf(directory, "ep", r.serial, fields);
  mesh::PictureView view;
  view.edges = false;
  view.title = "activation time [ms]";
  view.no_value_label = "not activated";  // non-conductive regions and nodes never reached: grey
  const std::vector<double>& shown = r.activation_time;
  mesh::PictureView cut = view;
  cut.clip_normal = {0.0, 1.0, 0.0};
  cut.clip_offset = c.mesh.kind == "niederer_slab" ? 0.5 * c.mesh.slab_Ly * 1e-3 : 0.0;
  cut.azimuth_deg = 90.0;
  cut.elevation_deg = 10.0;
  cut.title = "activation time [ms], cut";
  write_file_atomic(directory + "/activation.svg",
                    mesh::combine_svgs({mesh::scalar_svg(r.serial, shown, "AT [ms]", view),
                                        mesh::scalar_svg(r.serial, shown, "AT [ms]", cut)},
                                       view.width, view.height));
  if (c.ep.calcium_write && r.calcium.n_samples > 0) write_calcium_h5(directory + "/calcium.h5", r.calcium);
}

CaseKind ep_case_kind() {
  CaseKind kind;
  kind.name = kEpCaseKind;
  kind.description =
      "Cardiac electrophysiology: monodomain (TTP06/CRN, P1/P2, IMEX BDF1/BDF2, ICI/SVI, PETSc CG+AMG),\n"
      "anisotropic eikonal and reaction-eikonal, with impulse sites, a fast endocardial layer and LBBB.\n"
      "Units: mm, ms, mV, S/m. Fields in OUT/fields/ (ep.xdmf, activation.svg).\n"
      "Impulse sites: one [[ep.sites]] table per site (keys ep.sites[i].*; shown with one example site).";
  kind.declare = [](const RawCase& raw, ParameterRegistry& registry) { declare_ep_case(raw, registry); };
  kind.run = [](const RawCase& raw, const ParameterValues& values, ProgressLine& progress) {
    return run_ep(raw, values, progress);
  };
  kind.variants = {"ep.method=eikonal", "ep.method=reaction_eikonal"};
  kind.array_examples = {"ep.sites[0].name=site0"};  // lists the ep.sites[i].* keys
  return kind;
}

}  // namespace heartemu::ep
