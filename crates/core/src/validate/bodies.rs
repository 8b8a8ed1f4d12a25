//! Bodies: a known material, a velocity and shape vectors of the scene's dimension, and a
//! shape that fills at least one lattice point, every one of them inside the domain.

use super::context::Ctx;
use super::materials::MaterialNames;
use crate::geometry::{Aabb, Heightfield};
use crate::scene::{Body, BodySpec, SceneError, ShapeSpec};
use crate::shapes::fill_shape;
use nalgebra::SVector;

/// The bodies in file order; `terrain` is the scene's first heightfield (for layer bodies).
pub(super) fn bodies<const D: usize>(
    cx: &Ctx<'_>,
    specs: &[BodySpec],
    names: &MaterialNames<'_>,
    dp: f64,
    domain: &Aabb<D>,
    terrain: Option<&Heightfield>,
) -> Result<Vec<Body<D>>, SceneError> {
    let mut bodies = Vec::with_capacity(specs.len());
    for (i, body) in specs.iter().enumerate() {
        let base = format!("bodies[{i}]");
        let material = names.index(cx, &body.material, &format!("{base}.material"))?;
        let velocity = match &body.velocity {
            Some(v) => cx.vector::<D>(v, &format!("{base}.velocity"))?,
            None => SVector::zeros(),
        };
        check_shape_vectors::<D>(cx, &body.shape, &format!("{base}.shape"))?;
        let points = fill_shape::<D>(&body.shape, dp, terrain)
            .map_err(|m| cx.err(format!("{base}.shape"), m))?;
        if points.is_empty() {
            return Err(cx.err(
                format!("{base}.shape"),
                format!(
                    "contains no lattice point at dp = {} (too small or degenerate)",
                    cx.num(dp)
                ),
            ));
        }
        let outside: Vec<_> = points.iter().filter(|p| !domain.contains(p)).collect();
        if let Some(first) = outside.first() {
            return Err(cx.err(
                format!("{base}.shape"),
                format!(
                    "{} of {} lattice points lie outside the domain (first at {}; domain {} .. {})",
                    outside.len(),
                    points.len(),
                    fmt_vec(first),
                    fmt_vec(&domain.min),
                    fmt_vec(&domain.max)
                ),
            ));
        }
        bodies.push(Body::<D> {
            name: body.name.clone(),
            shape: body.shape.clone(),
            material,
            phase: body.phase,
            velocity,
        });
    }
    Ok(bodies)
}

fn fmt_vec<const D: usize>(v: &SVector<f64, D>) -> String {
    let parts: Vec<String> = v.iter().map(|&x| crate::scene::compact_number(x)).collect();
    format!("[{}]", parts.join(", "))
}

/// Vector lengths of a shape, reported at their JSON path (`bodies[0].shape.box.min`).
fn check_shape_vectors<const D: usize>(
    cx: &Ctx<'_>,
    shape: &ShapeSpec,
    path: &str,
) -> Result<(), SceneError> {
    match shape {
        ShapeSpec::Box { min, max } => {
            let a = cx.vector::<D>(min, &format!("{path}.box.min"))?;
            let b = cx.vector::<D>(max, &format!("{path}.box.max"))?;
            if let Some(k) = (0..D).find(|&k| a[k] >= b[k]) {
                return Err(cx.err(
                    format!("{path}.box"),
                    format!(
                        "min must be < max on every axis; axis {k} has {} ≥ {}",
                        cx.num(a[k]),
                        cx.num(b[k])
                    ),
                ));
            }
        }
        ShapeSpec::Polygon { vertices } => {
            cx.points2(vertices, &format!("{path}.polygon.vertices"))?
        }
        ShapeSpec::Triangle { vertices } => {
            cx.points2(vertices, &format!("{path}.triangle.vertices"))?
        }
        ShapeSpec::ExtrudedPolygon { vertices, .. } => {
            cx.points2(vertices, &format!("{path}.extruded_polygon.vertices"))?
        }
        ShapeSpec::HeightfieldLayer {
            surface,
            footprint,
            depth,
        } => {
            cx.points2(footprint, &format!("{path}.heightfield_layer.footprint"))?;
            cx.positive(*depth, &format!("{path}.heightfield_layer.depth"))?;
            if let Some(s) = surface {
                Heightfield::from_spec(s).map_err(|e| {
                    cx.err(
                        format!("{path}.heightfield_layer.surface.{}", e.path),
                        e.message,
                    )
                })?;
            }
        }
    }
    Ok(())
}
