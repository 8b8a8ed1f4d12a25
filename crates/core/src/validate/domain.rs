//! The frame of the scene: its declared dimension, the spacing `dp` and the domain box.

use super::context::Ctx;
use crate::geometry::Aabb;
use crate::scene::{BoxSpec, SceneError};

/// The file's `dimension` must be the one the scene is being read in.
pub(super) fn dimension<const D: usize>(cx: &Ctx<'_>, declared: usize) -> Result<(), SceneError> {
    if declared != D {
        return Err(cx.err(
            "dimension",
            format!("is {declared} but the scene is being read as {D}D"),
        ));
    }
    Ok(())
}

/// A positive `dp` and a domain box of at most 1e9 spacings per axis.
pub(super) fn domain<const D: usize>(
    cx: &Ctx<'_>,
    dp: f64,
    spec: &BoxSpec,
) -> Result<Aabb<D>, SceneError> {
    cx.positive(dp, "dp")?;
    let domain = cx.aabb::<D>(spec, "domain")?;
    // Keep lattice indices exact and grids finite: at most 1e9 spacings per axis.
    if let Some(k) = (0..D).find(|&k| {
        (domain.max[k] - domain.min[k]) / dp > 1e9
            || domain.min[k].abs().max(domain.max[k].abs()) / dp > 1e15
    }) {
        return Err(cx.err(
            "domain",
            format!(
                "axis {k} spans {:.3e} spacings of dp = {}; at most 1e9",
                (domain.max[k] - domain.min[k]) / dp,
                cx.num(dp)
            ),
        ));
    }
    Ok(domain)
}

/// The largest gravity a scene may have (m/s²): 1000 g, far above a geotechnical centrifuge's
/// 100–300 g; beyond it the methods' sound speeds and time steps lose meaning.
pub const MAX_GRAVITY: f64 = 9.81e3;

/// Gravity: a vector of the scene's dimension (checked by the caller) of at most
/// [`MAX_GRAVITY`].
pub(super) fn gravity<const D: usize>(
    cx: &Ctx<'_>,
    g: &nalgebra::SVector<f64, D>,
) -> Result<(), SceneError> {
    // The largest component first: |g|² overflows for components near 1e154 and above.
    let big = g.amax();
    let m = if big <= MAX_GRAVITY { g.norm() } else { big };
    if m.is_nan() || m > MAX_GRAVITY {
        return Err(cx.err(
            "gravity",
            format!(
                "|g| ≥ {} m/s² is beyond any physical gravity (at most {} m/s², 1000 g)",
                cx.num(m),
                cx.num(MAX_GRAVITY)
            ),
        ));
    }
    Ok(())
}
