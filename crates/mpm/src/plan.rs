//! The stage plan: the named stages of one MPM step, and [`build_plan`], the one function that
//! chooses them from the scene and `numerics.mpm` and lists the terms it leaves out (the
//! report's `skipped`). A stage the scene does not need is not in the plan, rather than a
//! branch inside a loop.

use crate::geostatic;
use crate::materials::MaterialModel;
use crate::numerics::{DampingOn, MpmNumerics, Scheme};
use landslide_core::scene::Scene;
use landslide_rheology::PressureSource;

/// One named stage of a step (the list is fixed when the solver is built).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Reorder the store by grid cell every `reorder_interval` steps (memory locality).
    Reorder,
    /// Bounding box → active grid; shape-function stencils; slab buckets.
    Stencils,
    /// P2G: mass, momentum, internal force −Σ V σ ∇N.
    P2g,
    /// Nodal velocity p/m and gravity m g.
    NodalVelocity,
    /// Terrain and wall contact on the interpolated nodal velocities p/m.
    InterpolatedContact,
    /// Local (Cundall) damping of the unbalanced nodal force (`damping_on = "nodes"`).
    Damping,
    /// Local (Cundall) damping of each point's acceleration over the step, after G2P
    /// (`damping_on = "points"`).
    PointDamping,
    /// v_i ← v_i + dt f_i/m_i.
    Integrate,
    /// Terrain and wall contact on the nodes.
    Contact,
    /// G2P: particle velocity (FLIP/PIC blend or APIC) and grid velocity for the move.
    G2p,
    /// MUSL: map the updated particle momenta back to the grid.
    Remap,
    /// MUSL: contact again on the remapped nodal velocities.
    RemapContact,
    /// Velocity gradient L = Σ v_i ⊗ ∇N_i, volume ratio J, density, EOS pressure, stress
    /// update through the rheology trait.
    Constitutive,
    /// x_p ← x_p + dt Σ N_i v_i.
    Move,
    /// Points slightly behind a boundary are put back on it (deep ones stop the run).
    Project,
    /// NaN, domain and penetration checks.
    Check,
    // The two-phase stages (scenes with saturated soil only; `crate::water`).
    /// P2G of both fields: solid mass, momentum and mixture force; water masses, momentum,
    /// force and Darcy drag coefficient.
    P2gTwoPhase,
    /// Water nodal velocity and the water's gravity on both balances.
    WaterNodalVelocity,
    /// Water contact on the interpolated water velocities.
    WaterInterpolatedContact,
    /// Solid and water velocities with the drag implicit (replaces `Integrate`).
    DragIntegrate,
    /// Water contact on the updated water velocities.
    WaterContact,
    /// G2P of both fields (replaces `G2p`).
    G2pTwoPhase,
    /// MUSL remap of both momenta (replaces `Remap`).
    RemapTwoPhase,
    /// Water contact on the remapped water velocities.
    WaterRemapContact,
    /// Porosity, pore pressure, effective stress (replaces `Constitutive`).
    ConstitutiveTwoPhase,
    /// Water exchanged between the free-water points and the pores through the interface.
    WaterExchange,
    /// Water exchanged between each free-water point and the pores around it at the Darcy
    /// rate of their pressure difference (`crate::water::equalise`).
    WaterEqualise,
    // The periodic direction (`numerics.mpm.periodic` only; `crate::periodic`).
    /// Ghost nodes' mass, momentum and force added to their canonical images and copied back.
    PeriodicFold,
    /// Ghost nodes given their canonical node's state again (before a gather).
    PeriodicSync,
    /// Points past one end of the period put back at the other (energy of the jump kept).
    PeriodicWrap,
    /// Sleeping (`numerics.sleep` only; `crate::sleep`): every point's sleep clock ticks;
    /// points calm for the hold time fall asleep.
    Sleep,
}

impl Stage {
    pub fn name(self) -> &'static str {
        match self {
            Stage::Reorder => "reorder points by cell",
            Stage::Stencils => "active grid + shape-function stencils",
            Stage::P2g => "P2G (mass, momentum, internal force)",
            Stage::NodalVelocity => "nodal velocity + gravity",
            Stage::InterpolatedContact => "grid contact on interpolated velocities",
            Stage::Damping => "local damping",
            Stage::PointDamping => "local damping of point accelerations",
            Stage::Integrate => "grid integrate",
            Stage::Contact => "grid contact (terrain, walls)",
            Stage::G2p => "G2P (particle velocity)",
            Stage::Remap => "MUSL remap of momenta",
            Stage::RemapContact => "grid contact on remapped velocities",
            Stage::Constitutive => "velocity gradient + constitutive update (rheology)",
            Stage::Move => "move points",
            Stage::Project => "project points onto boundaries",
            Stage::Check => "checks (NaN, domain, penetration)",
            Stage::P2gTwoPhase => "P2G two-phase (solid + water mass, momentum, forces, drag)",
            Stage::WaterNodalVelocity => "water nodal velocity + gravity",
            Stage::WaterInterpolatedContact => "water contact on interpolated velocities",
            Stage::DragIntegrate => "grid integrate with implicit Darcy drag",
            Stage::WaterContact => "water contact (terrain, walls)",
            Stage::G2pTwoPhase => "G2P two-phase (solid and water velocities)",
            Stage::RemapTwoPhase => "MUSL remap of solid and water momenta",
            Stage::WaterRemapContact => "water contact on remapped velocities",
            Stage::ConstitutiveTwoPhase => {
                "velocity gradients + porosity, pore pressure, effective stress"
            }
            Stage::WaterExchange => "free water <-> pore water exchange at the interface",
            Stage::WaterEqualise => "free water <-> pore pressure equalisation (Darcy)",
            Stage::PeriodicFold => "periodic fold of ghost nodes",
            Stage::PeriodicSync => "periodic sync of ghost nodes",
            Stage::PeriodicWrap => "periodic wrap of points",
            Stage::Sleep => "sleep clocks (numerics.sleep)",
        }
    }
}

/// The stages a step runs, in order, and the terms the scene does not need (with why).
#[derive(Clone, Debug, Default)]
pub struct Plan {
    pub stages: Vec<Stage>,
    pub skipped: Vec<String>,
}

/// The plan for `scene` with numerics `num`, its material `models`, which of them are
/// volumetrically smoothed (`smoothed`, per material; see `constitutive.rs`) and whether the
/// scene is two-phase (`two_phase`: it has saturated soil; `crate::water`). A two-phase plan
/// replaces P2G, the integration, G2P, the remap and the constitutive stage by their
/// two-phase versions and adds the water's nodal-velocity and contact stages; a one-phase plan
/// has none of them. With `sleeping` (`numerics.sleep` on) the step ends with the sleep
/// clocks ([`Stage::Sleep`]).
pub fn build_plan<const D: usize>(
    scene: &Scene<D>,
    num: &MpmNumerics,
    models: &[MaterialModel],
    smoothed: &[bool],
    two_phase: bool,
    sleeping: bool,
) -> Plan {
    let contact = !scene.boundaries.is_empty();
    let mut skipped = Vec::new();
    let any_full = models
        .iter()
        .any(|m| m.source == PressureSource::FullStress);
    if two_phase {
        if !geostatic::is_set_two_phase(scene, num) {
            skipped.push(
                "geostatic effective stress and hydrostatic pore pressure (numerics.mpm.initial_stress = zero or no gravity)"
                    .to_string(),
            );
        }
    } else {
        if any_full && !geostatic::is_set(scene, num, models) {
            skipped.push(
                "geostatic initial stress (numerics.mpm.initial_stress = zero or no gravity)"
                    .to_string(),
            );
        }
        skipped.push("two-phase water field (no saturated soil)".to_string());
    }
    if !contact {
        skipped.push("grid contact (no boundaries)".to_string());
    }
    // One stage or its two-phase replacement.
    let pick = |one: Stage, two: Stage| if two_phase { two } else { one };

    // A periodic direction is refused with saturated soil (`Mpm::new`).
    let periodic = num.periodic.is_some() && !two_phase;
    let mut stages = vec![
        Stage::Reorder,
        Stage::Stencils,
        pick(Stage::P2g, Stage::P2gTwoPhase),
    ];
    if periodic {
        stages.push(Stage::PeriodicFold);
    }
    stages.push(Stage::NodalVelocity);
    if two_phase {
        stages.push(Stage::WaterNodalVelocity);
    }
    if contact {
        stages.push(Stage::InterpolatedContact);
        if two_phase {
            stages.push(Stage::WaterInterpolatedContact);
        }
    }
    if num.damping > 0.0 {
        if num.damping_on == DampingOn::Nodes {
            stages.push(Stage::Damping);
        }
    } else {
        skipped.push("local damping (numerics.mpm.damping = 0)".to_string());
    }
    stages.push(pick(Stage::Integrate, Stage::DragIntegrate));
    if contact {
        stages.push(Stage::Contact);
        if two_phase {
            stages.push(Stage::WaterContact);
        }
    }
    if periodic {
        stages.push(Stage::PeriodicSync);
    }
    stages.push(pick(Stage::G2p, Stage::G2pTwoPhase));
    if num.damping > 0.0 && num.damping_on == DampingOn::Points {
        stages.push(Stage::PointDamping);
    }
    if num.scheme == Scheme::Musl {
        // Under periodicity the remap folds its own scatter (`p2g.rs`).
        stages.push(pick(Stage::Remap, Stage::RemapTwoPhase));
        if contact {
            stages.push(Stage::RemapContact);
            if two_phase {
                stages.push(Stage::WaterRemapContact);
            }
        }
        if periodic && contact {
            stages.push(Stage::PeriodicSync);
        }
    } else {
        skipped.push("MUSL remap (numerics.mpm.scheme = usl)".to_string());
    }
    stages.push(pick(Stage::Constitutive, Stage::ConstitutiveTwoPhase));
    if two_phase && num.free_water_field {
        stages.push(Stage::WaterExchange);
        stages.push(Stage::WaterEqualise);
    }
    stages.push(Stage::Move);
    if periodic {
        stages.push(Stage::PeriodicWrap);
    }
    if contact {
        stages.push(Stage::Project);
    }
    stages.push(Stage::Check);
    if sleeping {
        stages.push(Stage::Sleep);
    } else {
        skipped.push("sleeping points (numerics.sleep off)".to_string());
    }

    // Terms inside the constitutive stage (its volumetric smoothing and bulk viscosity).
    if smoothed.iter().any(|&b| b) && num.bulk_viscosity == 0.0 {
        skipped.push("bulk viscosity (numerics.mpm.bulk_viscosity = 0)".to_string());
    }
    for (m, &on) in models.iter().zip(smoothed) {
        if m.source == PressureSource::EquationOfState && !on {
            let why = if two_phase {
                "two-phase: the skeleton's and the water's pressures are per point"
            } else {
                "cell acoustic Reynolds number ρ0 c0 dx/η_max > 100, or numerics.mpm.volumetric_smoothing = false"
            };
            skipped.push(format!("volumetric smoothing of {} ({why})", m.name));
        }
    }
    Plan { stages, skipped }
}
