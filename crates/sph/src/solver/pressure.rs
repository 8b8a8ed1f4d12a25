//! The `Pressure` stage: every particle's pressure (EOS, −tr σ/3 of full-stress laws, Adami
//! wall pressure) and the per-particle inputs of the interaction pass (`Work`), rebuilt from
//! the store before each pass.
//!
//! Multiphase scenes: a saturated full-stress particle's stress column is the effective stress
//! σ′, its total stress σ′ − p_w I and its pressure −tr σ′/3 + p_w (the pore pressure of the
//! `PorePressure` stage); the pass inputs carry pressures and stresses without the 1/ρ² of
//! the standard form (`pass.rs`, multiphase form), and water particles carry
//! `pass::WATER_BIT` in their group.

use super::columns::cap;
use super::Sph;
use crate::numerics::BoundaryModel;
use crate::pass::{Pd, WATER_BIT};
use crate::runs::split_runs;
use landslide_core::Phase;
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

/// Per-particle inputs of the interaction pass, rebuilt at every `Pressure` stage (and the
/// artificial stress, at every `ArtificialStress` stage).
#[derive(Clone, Debug)]
pub(super) struct Work<const D: usize> {
    pub pd: Vec<Pd<D>>,
    /// σ/ρ² of full-stress particles, −p/ρ² I of the others (full-stress scenes only).
    pub sr2: Vec<SMatrix<f64, D, D>>,
    /// Velocity seen by the viscous term and the velocity gradient: the particle's own for
    /// moving particles, the no-slip ghost velocity for walls (Adami et al. 2012).
    pub vg: Vec<SVector<f64, D>>,
    pub is_wall: Vec<bool>,
    pub khyd: Vec<f64>,
    /// Full-stress moving particle, and the stresses of full-stress–wall pairs (`flags.full`).
    pub fs: Vec<bool>,
    pub wc: Vec<SMatrix<f64, D, D>>,
    /// Adami walls beyond the material's free surface (no pressure force; see
    /// `wall_pressure_adami`).
    pub dry: Vec<bool>,
    /// (p, ρ, dry, ghost velocity) of every particle from the Adami extrapolation (reused
    /// buffer).
    pub wall_state: Vec<super::boundaries::WallState<D>>,
    /// Artificial stress R/ρ² of full-stress laws (`flags.art` only).
    pub art: Vec<SMatrix<f64, D, D>>,
    /// Multiphase: total stress of full-stress particles (σ′ − p_w I when saturated), the
    /// stress the pass and the wall pairs use (multiphase scenes with a full-stress law only).
    pub total: Vec<nalgebra::Matrix3<f64>>,
}

impl<const D: usize> Work<D> {
    /// Buffers for `n` particles; `art`: with the artificial stress.
    pub fn new(n: usize, art: bool) -> Self {
        Self {
            pd: Vec::new(),
            sr2: Vec::new(),
            vg: Vec::new(),
            is_wall: Vec::new(),
            khyd: Vec::new(),
            fs: Vec::new(),
            wc: Vec::new(),
            dry: vec![false; n],
            wall_state: Vec::new(),
            art: if art {
                vec![SMatrix::zeros(); n]
            } else {
                Vec::new()
            },
            total: Vec::new(),
        }
    }

    /// Heap bytes of the buffers the per-particle figure of `Sph::heap_bytes` has always
    /// counted (`fs`, `wc` and `wall_state` are left out, as when it was measured).
    pub fn heap_bytes(&self) -> usize {
        cap(&self.dry)
            + cap(&self.art)
            + cap(&self.pd)
            + cap(&self.sr2)
            + cap(&self.vg)
            + cap(&self.is_wall)
            + cap(&self.khyd)
            + cap(&self.total)
    }
}

impl<const D: usize> Sph<D> {
    pub(super) fn pressure(&mut self) {
        let adami = self.num.boundary == BoundaryModel::Adami;
        if adami {
            self.wall_pressure_adami();
        }
        let n = self.store.len();
        let multi = self.flags.multi;
        let w = &mut self.work;
        w.pd.resize(n, Pd::default());
        w.is_wall.resize(n, false);
        w.khyd.resize(n, 0.0);
        let st = &mut self.store;
        let mats = &self.mats;
        let stress = st.stress.as_deref();
        // Multiphase: the pore pressure of saturated soil, and which particles are water.
        let pore = if multi {
            st.pore_pressure.as_deref()
        } else {
            None
        };
        let water_mask = self.multi.as_ref().map(|m| &m.masks.water[..]);
        let (phase, material, density, mass) = (&st.phase, &st.material, &st.density, &st.mass);
        let (position, velocity) = (&st.position, &st.velocity);
        let (full, dry) = (&self.cols.full, &w.dry);
        // Idle walls keep the inputs the first stage after the build gave them
        // (`Neighbours::idle_now`): the busy runs only (`runs.rs`).
        let runs = self.lists.runs_now(n);
        (
            runs.par_iter(),
            split_runs(&mut st.pressure, &runs),
            split_runs(&mut st.volume, &runs),
            split_runs(&mut w.pd, &runs),
            split_runs(&mut w.is_wall, &runs),
            split_runs(&mut w.khyd, &runs),
        )
            .into_par_iter()
            .flat_map_iter(|(r, p, vol, pd, isw, kh)| {
                r.clone().zip(
                    p.iter_mut()
                        .zip(vol.iter_mut())
                        .zip(pd.iter_mut())
                        .zip(isw.iter_mut())
                        .zip(kh.iter_mut()),
                )
            })
            .for_each(|(i, ((((p, vol), pd), isw), kh))| {
                let wall = phase[i] == Phase::Boundary;
                let mp = mats.of(phase, material, i);
                let rho = density[i];
                // With Adami walls `wall_pressure_adami` has just set every pressure.
                if !adami {
                    *p = mp.pressure(rho, stress.map(|s| &s[i]));
                    if let Some(pw) = pore {
                        if mp.full_stress && mp.pore {
                            *p += pw[i];
                        }
                    }
                }
                *vol = mass[i] / rho;
                let water = water_mask.is_some_and(|m| m[i]);
                *pd = Pd {
                    x: position[i],
                    v: velocity[i],
                    m: mass[i],
                    rho,
                    vol: *vol,
                    pr2: if multi { *p } else { *p / (rho * rho) },
                    pw2: match (mp.full_stress, multi) {
                        (true, false) => p.max(0.0) / (rho * rho),
                        (false, false) => *p / (rho * rho),
                        (true, true) => p.max(0.0),
                        (false, true) => *p,
                    },
                    c: mp.c0,
                    full: full[i],
                    group: if wall {
                        u32::MAX
                    } else if water {
                        material[i] as u32 | WATER_BIT
                    } else {
                        material[i] as u32
                    },
                    wet: if dry[i] { 0.0 } else { 1.0 },
                };
                *isw = wall;
                *kh = mp.khyd;
            });
        if multi {
            if self.flags.full {
                self.total_stress_inputs();
            }
        } else if self.flags.full {
            // σ/ρ² of full-stress particles, −p/ρ² I of the others (walls included).
            let w = &mut self.work;
            let st = &self.store;
            let (phase, material, density) = (&st.phase, &st.material, &st.density);
            let stress = st.stress.as_deref();
            w.sr2.resize(n, SMatrix::zeros());
            let pr = &st.pressure;
            let idle = self.lists.idle_now();
            w.sr2
                .par_iter_mut()
                .enumerate()
                .with_min_len(1024)
                .for_each(|(i, s)| {
                    if idle.get(i) == Some(&true) {
                        return;
                    }
                    let rho = density[i];
                    let inv = 1.0 / (rho * rho);
                    if mats.of(phase, material, i).full_stress {
                        let s3 = stress.map_or(nalgebra::Matrix3::zeros(), |s| s[i]);
                        for a in 0..D {
                            for b in 0..D {
                                s[(a, b)] = s3[(a, b)] * inv;
                            }
                        }
                    } else {
                        *s = SMatrix::<f64, D, D>::identity() * (-pr[i] * inv);
                    }
                });
        }
        if self.flags.full {
            self.wall_pair_stress();
        }
        if self.flags.stress {
            self.ghost_velocities();
        }
        self.lists.fresh = false;
    }

    /// Multiphase inputs of the pass with a full-stress law: the total stresses (σ′ − p_w I of
    /// saturated soil) and their D×D blocks without the 1/ρ² (`sr2`), −p I for the others.
    fn total_stress_inputs(&mut self) {
        let n = self.store.len();
        let st = &self.store;
        let mats = &self.mats;
        let (phase, material) = (&st.phase, &st.material);
        let w = &mut self.work;
        let (Some(stress), Some(pore)) = (st.stress.as_deref(), st.pore_pressure.as_deref()) else {
            return;
        };
        w.total.resize(n, nalgebra::Matrix3::zeros());
        w.sr2.resize(n, SMatrix::zeros());
        let pr = &st.pressure;
        (w.total.par_iter_mut(), w.sr2.par_iter_mut())
            .into_par_iter()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, (t, s))| {
                let mp = mats.of(phase, material, i);
                if mp.full_stress {
                    *t = if mp.pore {
                        stress[i] - nalgebra::Matrix3::identity() * pore[i]
                    } else {
                        stress[i]
                    };
                    *s = t.fixed_view::<D, D>(0, 0).into_owned();
                } else {
                    *t = nalgebra::Matrix3::zeros();
                    *s = SMatrix::<f64, D, D>::identity() * (-pr[i]);
                }
            });
    }
}
