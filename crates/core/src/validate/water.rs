//! The water fill: a known material, a finite level, a region box that overlaps the domain
//! and does not span more lattice points than a shape may.

use super::context::Ctx;
use super::materials::MaterialNames;
use crate::geometry::Aabb;
use crate::scene::{Material, SceneError, WaterSpec};
use crate::shapes::MAX_SHAPE_POINTS;

pub(super) fn water<const D: usize>(
    cx: &Ctx<'_>,
    w: &WaterSpec,
    names: &MaterialNames<'_>,
    dp: f64,
    domain: &Aabb<D>,
) -> Result<(), SceneError> {
    names.index(cx, &w.material, "water.material")?;
    if !w.level.is_finite() {
        return Err(cx.err("water.level", "must be a finite number"));
    }
    let (lo, hi) = (domain.min[D - 1], domain.max[D - 1]);
    if !(w.level > lo && w.level < hi) {
        return Err(cx.err(
            "water.level",
            format!(
                "the still-water level {} must lie inside the domain's vertical extent ({} to {})",
                cx.num(w.level),
                cx.num(lo),
                cx.num(hi)
            ),
        ));
    }
    let region = cx.aabb::<D>(&w.region, "water.region")?;
    if !(0..D).all(|k| region.min[k] < domain.max[k] && region.max[k] > domain.min[k]) {
        return Err(cx.err("water.region", "does not overlap the domain"));
    }
    let mut n = 1.0;
    for k in 0..D {
        let mut hi = region.max[k].min(domain.max[k]);
        if k == D - 1 {
            hi = hi.min(w.level);
        }
        n *= ((hi - region.min[k].max(domain.min[k])) / dp)
            .max(0.0)
            .floor()
            + 1.0;
    }
    if n > MAX_SHAPE_POINTS {
        return Err(cx.err(
            "water.region",
            format!(
                "spans about {n:.3e} lattice points at dp = {}, more than the limit of {:.0e}",
                cx.num(dp),
                MAX_SHAPE_POINTS
            ),
        ));
    }
    Ok(())
}

/// A saturated soil (a material with `pore_water`) needs the scene's water: a water fill or a
/// body of phase water whose density ρ_w is below the soil's saturated density.
pub(super) fn saturated_soils(
    cx: &Ctx<'_>,
    materials: &[Material],
    water_density: Option<f64>,
) -> Result<(), SceneError> {
    for m in materials.iter().filter(|m| m.pore_water.is_some()) {
        let path = format!("materials.{}.pore_water", m.name);
        let Some(rho_w) = water_density else {
            return Err(cx.err(
                path,
                "a saturated material needs water in the scene (a water fill or a body of phase water); none found",
            ));
        };
        if m.density <= rho_w {
            return Err(cx.err(
                format!("materials.{}.density", m.name),
                format!(
                    "with pore_water, density is the saturated bulk density and must exceed the water's {} kg/m³, got {}",
                    cx.num(rho_w),
                    cx.num(m.density)
                ),
            ));
        }
    }
    Ok(())
}
