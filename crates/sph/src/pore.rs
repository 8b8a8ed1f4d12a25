//! Pore-water pressure of saturated soil particles, the input of effective stress.
//!
//! A saturated soil particle carries the mixture (ρ_sat, total stress). Its pore pressure is
//!
//! ```text
//! p_w,i = p_h(x_i) + e_i,   p_h(x) = ρ_w |g| (z_w − x·ẑ)₊,
//! e_i = Σ_{j ∈ water} V_j W_ij (p_j − p_h(x_j)) / Σ_{j moving} V_j W_ij   (self included)
//! ```
//!
//! with ẑ = −g/|g| and z_w the still-water surface. `p_h` is the drained (no-seepage) pore
//! pressure below the free surface; `e_i` carries the water's own departure from hydrostatics
//! (the dynamic pressure in front of and behind a moving slide, the wave's load) into the soil
//! particles within one kernel support of free water, weighted by how much of their support is
//! water, and fades to zero inside the soil body.
//!
//! Why this choice: the soil of the workbench's water cases drains fast compared with the
//! motion (consolidation time L² γ_w/(k E_oed) ≈ 0.1 s for rzadkiewicz-2d's sand, k = 1e-3 m/s,
//! E_oed ≈ 10 MPa, L = 0.3 m; ≈ 0.2 s for paper 002's column, k = 1e-4 m/s, E_oed = 2.7 MPa,
//! L = 7.5 cm; the motions last ≈ 1 s and ≈ 1–5 s), so the excess pore pressure of the skeleton's
//! own contraction or dilation dissipates and the pore pressure inside is hydrostatic. At the
//! interface the pore water *is* the surrounding water: a purely hydrostatic p_w there would
//! hand the water's dynamic pressure (ρ_w v²/2 ≈ 2 kPa at 2 m/s, of the order of the sand's
//! effective stress ρ′ g d ≈ 3 kPa at 0.3 m depth) to the skeleton and make the front of a
//! slide spuriously strong. At rest e_i = 0 to round-off, and p′ = ρ′ g (depth) exactly.
//! The two-phase alternative (separate soil and water particles with Darcy drag, Bui &
//! Fukagawa 2013) resolves the excess pore pressure but doubles the particles in the soil.

use crate::kernel::Kernel;
use crate::pass::delta;
use landslide_core::neighbour::{NeighbourList, Periodic};
use nalgebra::SVector;
use rayon::prelude::*;

/// Hydrostatic pore pressure below a still-water surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hydrostatic<const D: usize> {
    /// ρ_w (kg/m³).
    pub water_density: f64,
    /// |g| (m/s²).
    pub g: f64,
    /// Unit vector against gravity.
    pub up: SVector<f64, D>,
    /// Height of the still-water surface along `up` (m).
    pub surface: f64,
}

impl<const D: usize> Hydrostatic<D> {
    /// `p_h(x) = ρ_w |g| (z_w − x·ẑ)₊` (Pa).
    #[inline]
    pub fn at(&self, x: &SVector<f64, D>) -> f64 {
        (self.water_density * self.g * (self.surface - x.dot(&self.up))).max(0.0)
    }
}

/// What the pore-pressure sum reads of every particle (indexed like the store).
pub struct PoreInput<'a, const D: usize> {
    pub position: &'a [SVector<f64, D>],
    pub mass: &'a [f64],
    pub density: &'a [f64],
    /// Saturated soil particle (its pore pressure is computed; 0 elsewhere).
    pub saturated: &'a [bool],
    /// Water particle.
    pub water: &'a [bool],
    /// Moving particle (soil or water; walls are not material).
    pub moving: &'a [bool],
}

/// Pore pressure of every saturated soil particle into `out` (0 for every other particle);
/// `water_pressure(j)` is the EOS pressure of water particle j.
pub fn pore_pressures<const D: usize>(
    kernel: &Kernel,
    nl: &NeighbourList,
    periodic: &Option<Periodic>,
    hydro: &Hydrostatic<D>,
    inp: &PoreInput<'_, D>,
    water_pressure: &(dyn Fn(usize) -> f64 + Sync),
    out: &mut [f64],
) {
    let w0 = kernel.w(0.0);
    out.par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, pw)| {
            if !inp.saturated[i] {
                *pw = 0.0;
                return;
            }
            let xi = &inp.position[i];
            let vol = |k: usize| inp.mass[k] / inp.density[k];
            let (mut excess, mut support) = (0.0, vol(i) * w0);
            for &j in nl.of(i) {
                let j = j as usize;
                if j == i || !inp.moving[j] {
                    continue;
                }
                let vw = vol(j) * kernel.w(delta(periodic, xi, &inp.position[j]).norm());
                support += vw;
                if inp.water[j] {
                    excess += vw * (water_pressure(j) - hydro.at(&inp.position[j]));
                }
            }
            *pw = hydro.at(xi) + excess / support;
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::KernelKind;
    use landslide_core::neighbour::CellList;

    /// A 16 × 16 lattice (dp = 1, V = 1): rows 0–7 saturated soil, rows 8–15 water; still
    /// water surface at y = 16 (the top of the lattice), ρ_w g = 1e4 Pa/m.
    fn layered() -> (Kernel, NeighbourList, Vec<SVector<f64, 2>>, Hydrostatic<2>) {
        let x: Vec<_> = (0..256)
            .map(|k| SVector::<f64, 2>::new((k % 16) as f64 + 0.5, (k / 16) as f64 + 0.5))
            .collect();
        let kernel = Kernel::new(KernelKind::WendlandC2, 2f64.sqrt(), 2);
        let nl = CellList::build(&x, kernel.support()).neighbour_list(kernel.support());
        let hydro = Hydrostatic {
            water_density: 1000.0,
            g: 10.0,
            up: SVector::<f64, 2>::new(0.0, 1.0),
            surface: 16.0,
        };
        (kernel, nl, x, hydro)
    }

    fn run(water_p: &(dyn Fn(usize) -> f64 + Sync)) -> Vec<f64> {
        let (kernel, nl, x, hydro) = layered();
        let sat: Vec<bool> = (0..256).map(|k| k / 16 < 8).collect();
        let water: Vec<bool> = sat.iter().map(|s| !s).collect();
        let inp = PoreInput {
            position: &x,
            mass: &vec![1.0; 256],
            density: &vec![1.0; 256],
            saturated: &sat,
            water: &water,
            moving: &vec![true; 256],
        };
        let mut out = vec![f64::NAN; 256];
        pore_pressures(&kernel, &nl, &None, &hydro, &inp, water_p, &mut out);
        out
    }

    #[test]
    fn hydrostatic_water_gives_the_hydrostatic_pore_pressure_everywhere() {
        // Reference: p_w = ρ_w g (16 − y) when the water is hydrostatic (e_j = 0 exactly,
        // tolerance round-off 1e-9 relative); water particles get 0 (not saturated soil).
        let (_, _, x, hydro) = layered();
        let out = run(&|j| hydro.at(&x[j]));
        for k in 0..256 {
            let expect = if k / 16 < 8 {
                1e4 * (16.0 - x[k][1])
            } else {
                0.0
            };
            assert!(
                (out[k] - expect).abs() <= 1e-9 * 1.6e5,
                "{k}: {} vs {expect}",
                out[k]
            );
        }
    }

    #[test]
    fn water_excess_pressure_enters_the_surface_soil_and_fades_inside() {
        // A uniform excess e0 = 500 Pa in the water. Reference (direct sum of Wendland C2,
        // h = √2 dp, over this lattice): the surface soil row (y = 7.5) has 0.2371 of its
        // kernel support Σ V W = 1.0063 in water (the rows 1 and 2 dp above), so it gets
        // 0.2371 e0; the row below (y = 6.5) 0.0122 e0 (only the row 2 dp above is within
        // 2h = 2.83 dp); two rows down (y = 5.5) nothing. Tolerance 1e-3 of e0 (round-off).
        let (_, _, x, hydro) = layered();
        let e0 = 500.0;
        let out = run(&|j| hydro.at(&x[j]) + e0);
        let frac = |k: usize| (out[k] - 1e4 * (16.0 - x[k][1])) / e0;
        let (surface, below, inner) = (16 * 7 + 8, 16 * 6 + 8, 16 * 5 + 8);
        assert!(
            (frac(surface) - 0.2371).abs() < 1e-3,
            "surface {}",
            frac(surface)
        );
        assert!((frac(below) - 0.0122).abs() < 1e-3, "below {}", frac(below));
        assert!(frac(inner).abs() < 1e-9, "inner {}", frac(inner));
    }

    #[test]
    fn hydrostatic_is_zero_above_the_surface() {
        let (_, _, _, hydro) = layered();
        assert_eq!(hydro.at(&SVector::<f64, 2>::new(3.0, 17.0)), 0.0);
        assert_eq!(hydro.at(&SVector::<f64, 2>::new(3.0, 15.0)), 1e4);
    }
}
