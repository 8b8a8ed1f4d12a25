//! The constitutive stage: per point the velocity gradient from the grid, the volume ratio J,
//! the density, the EOS pressure and the stress update through the `Rheology` trait; for the
//! volumetrically smoothed EOS materials the cell-mean volume change and pressure and the
//! artificial bulk viscosity first ([`VolumetricSmoothing`]).

use crate::materials::MaterialModel;
use crate::numerics::MpmNumerics;
use crate::parallel::{POINTS_PER_HEAVY_TASK, POINTS_PER_TASK};
use crate::solver::Mpm;
use crate::transfer::gradient;
use landslide_rheology::{PressureSource, Rheology, StressInput};
use nalgebra::SMatrix;
use rayon::prelude::*;

/// Volumetric smoothing of the EOS materials (see `Mpm::smoothed_pressure` for what and
/// why): which materials are smoothed, and the per-step scratch of the cell means.
#[derive(Clone, Debug, Default)]
pub struct VolumetricSmoothing {
    /// Per material: smoothed or not (EOS laws only).
    pub materials: Vec<bool>,
    /// Whether any material is.
    pub any: bool,
    /// Per point the step's volume ratio and cell, per cell Σ V ΔJ (then Σ V p) and Σ V.
    dj: Vec<f64>,
    cell_of: Vec<u32>,
    cell_sum: Vec<[f64; 2]>,
}

impl VolumetricSmoothing {
    /// An EOS material is smoothed if `numerics.mpm.volumetric_smoothing` says so, by default
    /// when its cell acoustic Reynolds number `ρ0 c0 dx/η_max ≤ 100` (the viscoplastic soils;
    /// not water, which one pressure per cell leaves undamped within a cell; README).
    pub fn new(models: &[MaterialModel], num: &MpmNumerics, dx: f64) -> Self {
        let materials: Vec<bool> = models
            .iter()
            .map(|m| {
                m.source == PressureSource::EquationOfState
                    && num
                        .volumetric_smoothing
                        .unwrap_or(m.eta_max > 0.0 && m.rho0 * m.c0 * dx / m.eta_max <= 100.0)
            })
            .collect();
        Self {
            any: materials.iter().any(|&b| b),
            materials,
            ..Default::default()
        }
    }

    /// No material smoothed (the two-phase step keeps every pressure per point).
    pub fn none(materials: usize) -> Self {
        Self {
            materials: vec![false; materials],
            ..Default::default()
        }
    }

    pub fn heap_bytes(&self) -> usize {
        self.dj.capacity() * 8 + self.cell_of.capacity() * 4 + self.cell_sum.capacity() * 16
    }
}

impl<const D: usize> Mpm<D> {
    /// Per point: the velocity gradient `L = Σ v_i ⊗ ∇N_i` from this step's final nodal
    /// velocities (remapped under MUSL), `J ← J det(I + dt L)` (kept as V = V0 J), ρ = m/V,
    /// then the law's stress update. The gradient is taken here, not in a pass of its own,
    /// so no per-point L is stored.
    #[inline(never)]
    pub(crate) fn constitutive(&mut self, dt: f64) {
        self.nonlocal_strain();
        if self.smoothing.any {
            self.smoothed_pressure(dt);
        }
        let smooth_mat = &self.smoothing.materials;
        let models = &self.models;
        let (inv, grid, stencils) = (self.inv_dx, &self.grid, &self.stencils);
        let st = &mut self.store;
        let pos = &st.position;
        let k = st.plastic_state_len.max(1);
        let state: &mut [f64] = match &mut st.plastic_state {
            Some(s) => s,
            None => &mut self.no_state,
        };
        let stress = st.stress.as_mut().expect("allocated in new");
        // Sleeping points keep stress, volume, density, pressure and law state.
        let asleep = self.sleep.as_ref().filter(|s| s.any).map(|s| &s.asleep[..]);
        stress
            .par_iter_mut()
            .with_min_len(POINTS_PER_HEAVY_TASK)
            .zip(st.volume.par_iter_mut())
            .zip(st.density.par_iter_mut())
            .zip(st.pressure.par_iter_mut())
            .zip(state.par_chunks_mut(k))
            .enumerate()
            .for_each(|(p, ((((sig, vol), rho), pres), s))| {
                if asleep.is_some_and(|a| a[p]) {
                    return;
                }
                let mm = &models[st.material[p] as usize];
                let l = gradient(&stencils[p], grid, inv, &(pos[p] * inv), |n| n.velocity);
                // Smoothed EOS points: volume, density and the cell pressure are already set.
                let p_eos = if smooth_mat[st.material[p] as usize] {
                    *pres
                } else {
                    *vol *= det(&(SMatrix::<f64, D, D>::identity() + l * dt));
                    *rho = st.mass[p] / *vol;
                    match mm.source {
                        PressureSource::EquationOfState => mm.eos.pressure(*rho, mm.rho0, mm.c0),
                        PressureSource::FullStress => 0.0,
                    }
                };
                let out = mm.law.update(
                    &StressInput {
                        velocity_gradient: l,
                        dt,
                        stress: *sig,
                        pressure: p_eos,
                        density: *rho,
                    },
                    &mut s[..mm.state_len],
                );
                *sig = out.stress;
                *pres = match mm.source {
                    PressureSource::EquationOfState => p_eos,
                    PressureSource::FullStress => -sig.trace() / 3.0,
                };
            });
    }

    /// Volumetric smoothing of the EOS materials (a B-bar / Q1-P0 pair per grid cell):
    /// 1. the volume change `ΔJ_p = det(I + dt L_p)` is replaced by its V_p-weighted mean over
    ///    the EOS points of the point's grid cell (the cell's total volume change is kept);
    /// 2. each point's EOS pressure from its own density is replaced by the V_p-weighted mean
    ///    pressure of the cell.
    ///
    /// Both are needed: with (1) alone the internal force works on each point's own
    /// divergence with its own pressure while the stored energy follows the mean divergence,
    /// and the difference feeds energy in (measured: a free-slip slab blew up after 6–8 s);
    /// with both, the work `Σ V_p p̄ div_p = p̄ Σ V_p div_p` equals the stored-energy rate.
    ///
    /// Why: with no slip on a surface that is not a grid line the held nodes form a staircase,
    /// the interpolated velocity in the cells along it is not divergence-free, and every point
    /// there is compressed or dilated at its own rate; with the stiff EOS (c0 ≈ 300 m/s) the
    /// layer locks (measured on the paper-001 slab: density ±3 %, pressures ±5 MPa against
    /// 60 kPa hydrostatic, the slab stopped within 2 s). Same idea as Q1-P0 elements and the
    /// strain smoothing of Anura3D (paper 002's code). The cell is the grid cell, not the dual
    /// cell of the nearest node, whose mean misses the node-checkerboard (hourglass) mode.
    /// Sums run serially in point order, so results are thread-count independent.
    ///
    /// 3. artificial bulk viscosity (`numerics.mpm.bulk_viscosity` b1, default 1): the cell
    ///    pressure gets `q = −b1 ρ0 c0 dx ε̇_v` with `ε̇_v = (ΔJ̄ − 1)/dt` the cell's volumetric
    ///    strain rate (von Neumann & Richtmyer 1950; Wilkins 1980, J. Comput. Phys. 36; the
    ///    linear term of Anura3D's bulk viscosity damping). The stored pressure includes q.
    ///    Why: nothing else damps the volumetric modes of the weakly compressible soil (its
    ///    viscosity is deviatoric, FLIP 0.999 keeps the particle velocities' null space), and
    ///    at a sparse front (nodes with 10–25 % of a full node's mass) the ringing grew until
    ///    points were flung (measured on aso-bridge-2d: J ± 4–6 %, p ± 10–40 MPa against
    ///    0.5 MPa hydrostatic, point speeds swinging by 50 m/s in 20 steps, up to 109 m/s
    ///    against the 68 m/s free fall from the crown; README).
    #[inline(never)]
    pub(crate) fn smoothed_pressure(&mut self, dt: f64) {
        let (inv, grid, stencils) = (self.inv_dx, &self.grid, &self.stencils);
        let models = &self.models;
        let st = &mut self.store;
        let n = st.len();
        let layout = &grid.layout;
        self.smoothing.dj.resize(n, 1.0);
        self.smoothing.cell_of.resize(n, 0);
        let periodic = self.periodic.as_ref();
        // A sleeping point counts in its cell's means with no volume change (ΔJ = 1) and its
        // own pressure, and keeps its volume, density and pressure (`crate::sleep`).
        let asleep = self.sleep.as_ref().filter(|s| s.any).map(|s| &s.asleep[..]);
        let awake = |p: usize| !asleep.is_some_and(|a| a[p]);
        {
            let pos = &st.position;
            self.smoothing
                .dj
                .par_iter_mut()
                .with_min_len(POINTS_PER_HEAVY_TASK)
                .zip(self.smoothing.cell_of.par_iter_mut())
                .enumerate()
                .for_each(|(p, (dj, cell))| {
                    let x = pos[p] * inv;
                    *dj = if awake(p) {
                        let l = gradient(&stencils[p], grid, inv, &x, |n| n.velocity);
                        det(&(SMatrix::<f64, D, D>::identity() + l * dt))
                    } else {
                        1.0
                    };
                    let mut k = 0usize;
                    for a in 0..D {
                        let mut c = x[a].floor() as i64;
                        if let Some(p) = periodic.filter(|p| p.axis == a) {
                            // A cell straddling the period's ends is one cell.
                            c = p.wrap_cell(c);
                        }
                        k += (c - layout.lo[a]) as usize * layout.stride[a];
                    }
                    *cell = k as u32;
                });
        }
        let eos = &self.smoothing.materials;
        let is_eos = |p: usize| eos[st.material[p] as usize];
        self.smoothing.cell_sum.clear();
        self.smoothing.cell_sum.resize(grid.nodes.len(), [0.0; 2]);
        for p in 0..n {
            if is_eos(p) {
                let c = &mut self.smoothing.cell_sum[self.smoothing.cell_of[p] as usize];
                c[0] += st.volume[p] * self.smoothing.dj[p];
                c[1] += st.volume[p];
            }
        }
        let (cell_sum, cell_of) = (&self.smoothing.cell_sum, &self.smoothing.cell_of);
        let mass = &st.mass;
        let material = &st.material;
        st.volume
            .par_iter_mut()
            .with_min_len(POINTS_PER_TASK)
            .zip(st.density.par_iter_mut())
            .zip(st.pressure.par_iter_mut())
            .zip(self.smoothing.dj.par_iter_mut())
            .enumerate()
            .for_each(|(p, (((vol, rho), pres), dj))| {
                let mm = &models[material[p] as usize];
                if eos[material[p] as usize] && awake(p) {
                    let c = cell_sum[cell_of[p] as usize];
                    // The cell's mean volume ratio of this step (read by the bulk viscosity).
                    *dj = c[0] / c[1];
                    *vol *= *dj;
                    *rho = mass[p] / *vol;
                    *pres = mm.eos.pressure(*rho, mm.rho0, mm.c0);
                }
            });
        let mut sums = std::mem::take(&mut self.smoothing.cell_sum);
        sums.iter_mut().for_each(|c| *c = [0.0; 2]);
        for p in 0..n {
            if eos[st.material[p] as usize] {
                let c = &mut sums[self.smoothing.cell_of[p] as usize];
                c[0] += st.volume[p] * st.pressure[p];
                c[1] += st.volume[p];
            }
        }
        // Artificial bulk viscosity on the cell's volumetric strain rate (one value per cell,
        // like the pressure it is added to): q = −b1 ρ0 c0 dx ε̇_v, ε̇_v = (ΔJ̄ − 1)/dt.
        let (b1, dx) = (self.num.bulk_viscosity, self.dx);
        st.pressure
            .par_iter_mut()
            .with_min_len(POINTS_PER_TASK)
            .zip(st.material.par_iter())
            .zip(self.smoothing.cell_of.par_iter())
            .zip(self.smoothing.dj.par_iter())
            .enumerate()
            .for_each(|(p, (((pres, &m), &cell), &dj))| {
                if eos[m as usize] && awake(p) {
                    let c = sums[cell as usize];
                    *pres = c[0] / c[1];
                    if b1 > 0.0 {
                        let mm = &models[m as usize];
                        *pres -= b1 * mm.rho0 * mm.c0 * dx * (dj - 1.0) / dt;
                    }
                }
            });
        self.smoothing.cell_sum = sums;
    }
}

/// Determinant for D = 1, 2, 3 (the dimensions a scene can have).
#[inline(always)]
pub(crate) fn det<const D: usize>(m: &SMatrix<f64, D, D>) -> f64 {
    match D {
        1 => m[(0, 0)],
        2 => m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)],
        _ => {
            m[(0, 0)] * (m[(1, 1)] * m[(2, 2)] - m[(1, 2)] * m[(2, 1)])
                - m[(0, 1)] * (m[(1, 0)] * m[(2, 2)] - m[(1, 2)] * m[(2, 0)])
                + m[(0, 2)] * (m[(1, 0)] * m[(2, 1)] - m[(1, 1)] * m[(2, 0)])
        }
    }
}
