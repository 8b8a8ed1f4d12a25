//! Explicit material point method (MPM) over the workbench's shared particle store.
//!
//! The same scene file that SPH runs, with the same laws (`landslide-rheology`), seeding
//! and probes; only `numerics.mpm` ([`MpmNumerics`], every field defaulted) is MPM-specific.
//!
//! # One step (each line is a [`Stage`]; stages a scene does not need are not in the list)
//!
//! With `N_i(x_p)` the shape functions (tensor products, [`shape`]), `m_p`, `V_p`, `σ_p` the
//! point mass, volume and Cauchy stress:
//!
//! 1. active grid: the nodes covering the points' bounding box (plus padding), rebuilt every
//!    step, so only where material is; cell size dx = `particles_per_direction`·dp (2 by default).
//! 2. P2G: `m_i = Σ N_ip m_p`, `p_i = Σ N_ip m_p (v_p + C_p (x_i − x_p))` (C_p only for APIC),
//!    `f_i = −Σ V_p σ_p ∇N_ip + m_i g` (Sulsky, Chen & Schreyer 1994).
//! 3. contact on the interpolated nodal velocities `v_i = p_i/m_i` ([`contact`]; the first of
//!    the two contact passes of Bardenhagen et al. 2000), so that on a constrained node the
//!    FLIP increment below is the change of the constrained velocity only.
//! 4. local damping (optional, Cundall 1987; paper 002 uses α = 0.05):
//!    `f_i ← f_i − α |f_i| sign(v_i)` per component (`landslide_core::damping::cundall`, the
//!    rule SPH applies too).
//! 5. grid update `v_i* = v_i + dt f_i/m_i`, then contact with terrain and walls on the nodes
//!    ([`contact`], Bardenhagen et al. 2001): inward normal velocity removed, tangential
//!    velocity reduced by at most μ times the removed normal velocity (free slip: μ = 0,
//!    no slip: stick). A node whose tangential velocity that takes entirely *sticks*:
//!    zero velocity relative to the wall. Free slip and friction act on nodes within
//!    `contact_distance`·dx of the surface (default 1), no slip only on nodes on or behind it
//!    (`no_slip_distance`, default 0): no slip holds every node of its band whatever the
//!    approach, and a one-cell band glued a whole cell of material to a sloping terrain.
//! 6. G2P: FLIP/PIC blend `v_p ← θ (v_p + Σ N_ip (v_i* − v_i)) + (1 − θ) Σ N_ip v_i*`, or APIC
//!    `v_p = Σ N_ip v_i*`, `C_p = (4/dx²) Σ N_ip v_i* (x_i − x_p)ᵀ` (Jiang et al. 2015).
//! 7. MUSL (default; Sulsky et al. 1995, Nairn 2003): `v_i = Σ N_ip m_p v_p / m_i` again, with
//!    contact (a node that stuck in step 5 stays stuck); USL skips this and uses `v_i*`.
//! 8. per point: velocity gradient `L_p = Σ v_i ⊗ ∇N_ip`; volume ratio `J_p ← J_p det(I + dt L_p)`
//!    (kept as `V_p = J_p V_p⁰`), `ρ_p = m_p/V_p`; stress through the `Rheology` trait: EOS laws
//!    get `p = EOS(ρ_p)` and return `−p I + 2η D'`, elastoplastic laws integrate σ themselves.
//!    Viscoplastic EOS materials are volumetrically smoothed per grid cell
//!    (`volumetric_smoothing`; by default when `ρ0 c0 dx/η_max ≤ 100`; a B-bar / Q1-P0 pair): `det(I + dt L_p)` is replaced by its V-weighted cell mean and
//!    the pressure by the V-weighted cell mean of `EOS(ρ_p)`, so the internal force does the
//!    work the stored energy records. Without it, no slip on a terrain that is not a grid
//!    line (a staircase of held nodes whose interpolated velocity is not divergence-free)
//!    locks the nearly incompressible layer on it: paper 001's Aso slab stopped within 2 s
//!    (density ±3 %, pressure ±5 MPa against 60 kPa hydrostatic).
//!    The smoothed materials' cell pressure also gets an artificial bulk viscosity
//!    `q = −b1 ρ0 c0 dx ε̇_v` (`bulk_viscosity` b1, default 1; von Neumann & Richtmyer 1950,
//!    Wilkins 1980; Anura3D's bulk viscosity damping): their c0 is numerical, nothing else damps
//!    their volumetric modes, and without it points at the sparse front of aso-bridge-2d rang
//!    (J ± 4–6 %, p ± 10–40 MPa) and were flung at up to 109 m/s (free fall from the crown:
//!    68 m/s) and out of the domain. Stable step with it: `dx/(Q + √(Q² + c0²))`, `Q = b1 c0`.
//! 9. move `x_p ← x_p + dt Σ N_ip v_i*`; points that end slightly behind a boundary are put back
//!    on it, deeper ones (> `penetration_tolerance`·dx) stop the run (`StepError::Penetration`).
//! 10. checks: a NaN, a non-positive volume or a point outside the scene domain stops the run
//!     with the point's id; points are never deleted.
//!
//! With a periodic direction (`numerics.mpm.periodic`, [`periodic`]) three stages join:
//! after P2G the ghost nodes past the period's ends are folded onto their images (mass,
//! momentum and force summed, then copied back; the MUSL remap folds its momenta too), before
//! each gather the ghosts are given their images' state again, and after the move points
//! past an end re-enter at the other, the potential energy of the jump kept for the energy
//! check (`Solver::potential_energy_offset_j`). The period is a whole number of cells.
//!
//! With sleeping on (`numerics.sleep`, the rule of `landslide_core::sleep`; `sleep.rs`) a
//! last stage ticks every point's sleep clock: it runs while the point and every point sharing
//! a node of non-zero weight with it are slower than the bound, and a point whose clock
//! reaches the hold time sleeps (velocity zero). A sleeping point skips G2P, the constitutive
//! update, the remap, the move and the projection, keeps its stencil, and scatters its mass
//! and stress and gravity forces in P2G only where an awake point shares a node, so every
//! node an awake point reads holds what it would without sleeping; a fast point reaching its
//! nodes wakes it.
//!
//! The boundary geometry (which nodes are in a boundary's band, with which normals) is
//! evaluated once per node and step and reused by the three contact passes and the projection.
//!
//! Every stage is timed at every step (`landslide_core::stages::StageClock`, the rule SPH
//! follows too); the report's facts carry `stage_wall_seconds`, `"NN name" → seconds`.
//!
//! # Layout (which file owns which part)
//! * `solver.rs`: [`Mpm`], its fields (grouped by owner), [`Mpm::new`] (the assembly of the
//!   parts below, in order) and the `Solver` impl; `step` is the plan loop.
//! * `sleep.rs`: sleeping points (their flags, the live nodes, the clock stage, the facts).
//! * [`plan`]: the [`Stage`] enum, the stage names, and `build_plan`, the one function that
//!   chooses the stages and lists the skipped terms from the scene and `numerics.mpm`.
//! * [`numerics`]: `numerics.mpm`, parsed and defaulted. [`materials`]: per material the law,
//!   its pressure source, c0, wave speed and largest viscosity.
//! * [`geostatic`]: the initial stress (which kind, whether it is set, the K0 stress set on
//!   the store). `health.rs`: the checks of the seeded points, of the initial state and the
//!   per-step check (stage 10).
//! * `cover.rs`: stage 1 and the reorder (active grid, stencils, slab buckets);
//!   [`grid`]: the node box; [`shape`]: the 1D shape functions; [`transfer`]: stencils,
//!   their row-sliced visitors and the coloured scatter.
//! * `p2g.rs`: stage 2 and the MUSL remap scatter (7).
//! * `grid_update.rs`: nodal velocity and gravity, damping, integration, and the three
//!   contact passes (3, 4, 5, 7); [`contact`]: the boundary conditions on a node, their bands
//!   and the per-grid-box cache the passes and the projection read.
//! * `g2p.rs`: G2P (6), the move and the projection of points onto boundaries (9).
//! * `constitutive.rs`: stage 8 with the volumetric smoothing and the bulk viscosity.
//! * [`periodic`]: `numerics.mpm.periodic`, its checks, the ghost ↔ image pairs of the grid
//!   box, the fold, the sync and the wrap of the points.
//! * `timestep.rs`: the time-step rule (below). `report.rs`: the method report (facts, stage
//!   times) and the heap figure.
//!
//! # Time step
//! `dt = C dx / (c_p + |v|max)` with `c_p = √((K + 4G/3)/ρ)` from the law
//! (`Rheology::p_wave_speed`) for elastoplastic materials and the EOS sound speed `c0` for
//! the others, plus `dt ≤ C_ν ρ dx²/η_max` for viscous/viscoplastic laws. Unless the scene fixes
//! `eos.sound_speed`, `c0 = 10 · max(√(2 g H), |v0|max)` with H the vertical extent of the
//! material (the largest free-fall speed; Monaghan 1994's c0 ≥ 10 v_max rule, as in SPH).
//!
//! # Determinism and parallelism
//! The P2G scatter uses no float atomics: points are bucketed by axis-0 slabs of grid rows;
//! even slabs scatter in parallel into disjoint node slices, then odd slabs ([`transfer`]).
//! Every node sums its contributions in one fixed order, so results are bit-identical at any
//! thread count (tested at 1 and 2 threads). Gathers and the stress update are per point.
//!
//! # Initial stress
//! Elastoplastic materials start from the geostatic K0 stress ([`geostatic`]) by default when
//! gravity is non-zero: `σ_v` = weight of the overburden column, `σ_h = K0 σ_v`, K0 measured from
//! the law's own uniaxial-strain response (ν/(1 − ν)) unless `numerics.mpm.k0` sets it.
//!
//! # Defaults and why (measured)
//! Defaults: **uGIMP shape functions, MUSL, FLIP/PIC blend with θ = 0.999**. Each candidate was
//! run through the whole verification suite (`MPM_NUM='{...}' cargo test -p landslide-mpm`; the
//! figures and commands are in the crate README). Only uGIMP + MUSL + FLIP 0.999 (and linear +
//! MUSL + FLIP 0.999, which has cell-crossing noise in larger deformations) passes all of it:
//! * θ = 0.995 / 0.99: the PIC share is lost every step, and the elastic and viscous time steps
//!   are small, so these over-damp: short-column runout ΔL/L0 = 0.43 / 0.39 against 0.55 at
//!   0.999 (Lube et al. 2005: 0.60), Bingham profile error 7 % / 14 % against 1.6 %, and the
//!   block with μ > tanθ still creeps at 1 cm/s after it should have stopped (0.6 mm/s at 0.999).
//! * APIC: Bingham 2.1 % and the elastic bar pass, but runout 0.385 (fails the ±30 % band) and
//!   the stopped block creeps at 8 mm/s (APIC keeps the elastic ringing that rectifies at the
//!   contact).
//! * quadratic B-spline: its support reaches 1.5 cells past a node-imposed wall, so walls act
//!   on a thicker layer: the K0 column settles with σ_v error 8.9 % and a geostatic column does
//!   not stay at rest (5.8 cm/s); Bingham profile error 42 %.
//! * USL: the stopped block creeps at 6.5 mm/s (MUSL 0.6 mm/s); everything else passes.
//!
//! # References
//! * Sulsky, Chen & Schreyer (1994), CMAME 118; Sulsky, Zhou & Schreyer (1995), CPC 87.
//! * Bardenhagen, Brackbill & Sulsky (2000), CMAME 187; Bardenhagen et al. (2001), CMES 2.
//! * Bardenhagen & Kober (2004), CMES 5 (GIMP). Steffen, Kirby & Berzins (2008), IJNME 76.
//! * Nairn (2003), CMES 4 (USL/MUSL). Jiang et al. (2015), ACM TOG 34 (APIC).
//! * Cundall (1987) local damping; paper 002 (Anura3D submarine slide) α = 0.05, μ = 0.052.

mod checkpoint;
mod constitutive;
pub mod contact;
mod cover;
pub mod estimate;
mod g2p;
pub mod geostatic;
pub mod grid;
mod grid_update;
mod health;
pub mod materials;
mod nonlocal;
pub mod numerics;
mod p2g;
mod parallel;
pub mod periodic;
pub mod plan;
mod report;
pub mod shape;
mod sleep;
pub mod solver;
mod timestep;
pub mod transfer;
pub mod water;

pub use numerics::{InitialStress, MpmNumerics, Scheme, ShapeKind, Transfer};
pub use solver::{Mpm, Stage};
