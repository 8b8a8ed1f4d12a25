//! Weakly compressible SPH for the landslide workbench (`Sph<D>`, D = 2 or 3, f64).
//!
//! # Layout
//! One responsibility a file. The numerical building blocks are free functions over columns:
//!
//! | file | owns |
//! | --- | --- |
//! | `kernel.rs` | Wendland C2 and cubic-spline kernels |
//! | `numerics.rs` | `numerics.sph` (`SphNumerics`): every setting, its default and its checks |
//! | `walls.rs` | wall particles sampled from the scene's terrain and walls |
//! | `pass.rs` | the interaction pass: every pair term (continuity, δ-SPH, pressure or stress, artificial viscosity and stress, viscous operator, wall slip and friction, velocity gradient) |
//! | `stress.rs` | the law loops: EOS-law viscosities, full-stress updates, artificial stress, stress smoothing, wall-pair stresses |
//! | `pore.rs` | pore pressure of saturated soil: hydrostatic below the still water + the surrounding water's excess |
//! | `runs.rs` | the runs of busy particles (all but the idle walls) that the per-step loops walk |
//!
//! `solver/` is `Sph<D>`; each stage of a step is a method in the file of its part:
//!
//! | file | owns |
//! | --- | --- |
//! | `solver/mod.rs` | the solver's state, `Sph::new` (assembly from the scene), `step` (the plan loop), accessors |
//! | `solver/materials.rs` | per-material EOS, sound speed and law parameters (viscosity cap, negligible viscous stress), the walls' material, the hydrostatic start, the per-phase artificial viscosity |
//! | `solver/multiphase.rs` | soil and water as two phases: saturated and water materials, the `PorePressure` stage, the layered at-rest start, the report's `multiphase` entry |
//! | `solver/boundaries.rs` | periodic direction, wall particles and their contact columns, Adami wall pressure, ghost velocities, wall-pair stress, dynamic walls' density floor, kinematic wall contact |
//! | `solver/columns.rs` | the solver's per-particle columns permuted with the store (one `permute`) |
//! | `solver/plan.rs` | `Flags` (the optional terms a scene needs), `Stage` and its names, the plan, the skipped terms, stage timing (`landslide_core::stages::StageClock`) |
//! | `solver/neighbours.rs` | `Bin`: neighbour lists with the Verlet skin, sort by cell |
//! | `solver/active.rs` | the wall particles within reach of the moving material (the only ones with a list), their counts |
//! | `solver/pressure.rs` | `Pressure`: pressures and the inputs of the pass |
//! | `solver/interact.rs` | `Interact`: the pass variant, local damping (`landslide_core::damping::cundall`), time-step maxima |
//! | `solver/constitutive.rs` | `Constitutive`, `ArtificialStress`, `SmoothStress` |
//! | `solver/integrate.rs` | `Predict` and `Correct` (symplectic), `Verlet` |
//! | `solver/health.rs` | `Check` and the health limits |
//! | `solver/timestep.rs` | the stable time step |
//! | `solver/report.rs` | the run report |
//!
//! # Equations
//! With `x_ij = x_i − x_j`, `v_ij = v_i − v_j`, `V_j = m_j/ρ_j`, `∇W = F(r) x_ij`
//! (Wendland C2 by default, cubic spline optional; `h = coefh·√D·dp`, support 2h):
//!
//! * Continuity with density diffusion (δ-SPH, δ = 0.1; Molteni & Colagrossi 2009, with the
//!   hydrostatic part removed as in Fourtakas et al. 2019):
//!   `dρ_i/dt = ρ_i Σ_j V_j v_ij·∇W + 2δ h c0 Σ_j V_j [(ρ_i − ρ_j) − ρ0/c0² g·x_ij] F r²/(r² + η²)`.
//! * Tait EOS `p = c0² ρ0/γ [(ρ/ρ0)^γ − 1]`, `c0 = coefsound·√(|g| H)` (coefsound 20, H the
//!   height of the moving material), unless the material fixes its sound speed.
//! * Momentum: `dv_i/dt = −Σ_j m_j (p_i/ρ_i² + p_j/ρ_j² + Π_ij) ∇W + a_visc + g`, Monaghan
//!   artificial viscosity `Π_ij = −α (c_i + c_j) μ_ij/(ρ_i + ρ_j)` for approaching pairs,
//!   `μ_ij = h v_ij·x_ij/(r² + η²)`, α = 0.01, η² = 0.01 h².
//! * Viscous and viscoplastic laws (Newtonian, Bingham, Herschel–Bulkley–Papanastasiou,
//!   Coulomb yield; `PressureSource::EquationOfState`): the rheology crate returns
//!   `σ = −p I + 2 η D'` from the velocity gradient `L` (Bonet–Lok corrected); the solver uses
//!   its apparent viscosity η in the Morris, Fox & Zhu (1997) operator with the pair's
//!   viscosities (as Shao & Lo 2003 for Bingham fluids):
//!   `a_visc = Σ_j m_j (η_i + η_j)/(ρ_i ρ_j) · (x_ij·∇W)/(r² + η²) · v_ij`.
//!   This operator transmits the wall shear directly through `v_ij` (see Boundaries); the
//!   tensor form `Σ m_j (τ_i/ρ_i² + τ_j/ρ_j²)·∇W` needs the deviatoric stress *inside* the
//!   wall, and with τ = 0 there its one-sided sum pushes the first fluid layers forward,
//!   which made a Bingham channel slide over its walls.
//! * Elastoplastic laws (Mohr–Coulomb with softening, Drucker–Prager;
//!   `PressureSource::FullStress`) integrate the whole Cauchy stress (Bui et al. 2008) and
//!   enter the momentum equation as `Σ_j m_j (σ_i/ρ_i² + σ_j/ρ_j²)·∇W`, with the artificial
//!   stress of Gray, Monaghan & Swift (2001) against the tensile instability, Shepard
//!   smoothing of the mean stress every `stress_smoothing_interval` steps and of the whole
//!   tensor every `deviatoric_smoothing_interval`-th time, with empty space counted as
//!   stress-free (traction-free surface; `stress::smooth_stress`).
//!
//! # Water: soil and water as two phases (scenes with saturated soil)
//! A material with `pore_water` is a saturated soil whose particles carry the mixture
//! (ρ_sat, total stress); water particles are a Newtonian phase. Both live in the one
//! neighbour loop. Built only when the scene has saturated soil (`Flags::multi`): the plan
//! gains a `PorePressure` stage before each `Pressure` stage and runs the pass in its
//! multiphase form; dry and water-only scenes run exactly the single-phase code above (the
//! report's `skipped` says "soil–water terms (no saturated soil)").
//!
//! * **EOS per phase, one sound speed.** Each EOS phase k has its own Tait EOS
//!   `p = c0² ρ0k/γ [(ρ/ρ0k)^γ − 1]`; c0 is one value for all of them, the largest of the
//!   phases' own choices (coefsound·√(gH), fixed EOS speeds, elastic P-wave speeds), since the
//!   time step is bounded by the largest anyway (`summary.json`: `method_report.facts.
//!   multiphase.common_sound_speed_m_s`, with each phase's ρ0, c0 and B).
//! * **Pressure and stress across a density jump** (Fourtakas & Rogers 2016, the DualSPHysics
//!   form): `dv_i/dt = (1/ρ_i) Σ_j V_j (σ_i + σ_j)·∇W − Σ_j m_j Π_ij ∇W + a_visc + g`, σ = −p I
//!   for EOS particles, the total stress σ′ − p_w I for saturated elastoplastic soil. A uniform
//!   stress gives no force over a full support whatever the neighbours' densities
//!   (`Σ_j V_j ∇W ≈ 0`), which the standard `p_i/ρ_i² + p_j/ρ_j²` form does not (its
//!   `Σ_j m_j/ρ_j² ∇W` jumps with the density). Chosen over Hu & Adams' (2006) density-weighted
//!   inter-particle pressure because it is what DualSPHysics users run, needs no density
//!   summation and is momentum-conserving; at ratios 1.3–2.7 both are stable (Hu & Adams
//!   target 1000). Test: `two_fluids.rs`.
//! * **Interface viscosity**: the Morris operator with the pair viscosity
//!   `2 η_i η_j/(η_i + η_j)` between two materials (harmonic mean, Hu & Adams 2006), the
//!   arithmetic one within a material; each material its own artificial viscosity α (the
//!   scene's if it sets one, else 0.1 for elastoplastic soil and 0.01 for water and EOS soils),
//!   the harmonic mean across. A particle whose apparent viscosity is 0 (water whose 0.001 Pa·s
//!   is negligible) feels no viscous force and skips the term.
//! * **Density diffusion** within one material only (δ-SPH between particles of one phase).
//! * **Velocity gradient** of a particle from its own phase and the walls (the soil–water
//!   velocity jump is the interface's slip), computed only for particles whose law needs it.
//! * **Walls**: a wall particle's Adami pressure and no-slip ghost velocity come from its
//!   nearest material's neighbours (the hydrostatic correction ρ_f g·r across a layer
//!   interface is off by (ρ_h − ρ_l) g × the path in the other layer); EOS particles take a
//!   slip or friction wall's pressure force whole (its component along the wall is the
//!   kernel sum's hydrostatic support, not a shear), Coulomb friction as before.
//! * **Pore pressure** (`pore.rs`): `p_w,i = ρ_w |g| (z_w − z_i)₊ + e_i`, hydrostatic below the
//!   still-water surface plus the surrounding water's excess pressure
//!   `e_i = Σ_water V_j W_ij (p_j − p_h,j) / Σ_moving V_j W_ij` (drained soil, no seepage;
//!   why, in `pore.rs`). Stored in the `pore_pressure` column.
//! * **Effective stress**: pressure-dependent EOS laws (`coulomb_yield`: τy = c + p′ tanφ)
//!   receive `p′ = p − p_w` from the total EOS pressure; elastoplastic laws (Mohr–Coulomb,
//!   Drucker–Prager) integrate the effective stress σ′ in the stress column and the momentum
//!   equation sees σ′ − p_w I; the stress smoothing counts water as empty space for σ′ (the
//!   skeleton's surface is traction-free under water). Dry soils keep total stress exactly.
//! * **Initial state** (`solver/multiphase.rs`): every moving EOS particle starts at the
//!   density of its own EOS at the overburden of its lattice column (water above the soil
//!   surface + ρ_sat g × depth; `landslide_core::overburden`, shared with MPM), so a heavy layer
//!   under a light one starts in equilibrium; saturated elastoplastic soil at the K0 effective
//!   stress `σ′_v = −(p_v − p_h)`, `σ′_h = K0 σ′_v`, K0 the law's own uniaxial-strain ratio
//!   (ν/(1 − ν) when elastic; `landslide_rheology::k0`, shared with MPM; Potts & Zdravković
//!   1999, the "K0 procedure").
//!   Tests: `buoyancy.rs` (σ′_v = ρ′ g (H − z)), `submerged_slope.rs` (the limit tanθ = tanφ
//!   under water, and the wrong hold of a total-stress soil).
//! * **Integrator**: `rzadkiewicz-2d` (HBP) runs Verlet (one pass a step, 1.7× the speed, the
//!   wave within 0.5 % of symplectic); `rzadkiewicz-coulomb-2d` keeps the symplectic default:
//!   its cohesionless sand has no viscosity where p′ ≤ 0 and blew up under Verlet at dp 0.02
//!   (t = 0.35 s, ρ/ρ0 = 0.34 inside the slide). Case results, self-convergence, the yield-stress
//!   sensitivity and the cost: `crates/sph/WATER_RESULTS.md`.
//!
//! # Boundaries
//! Fixed wall particles sampled from terrain and walls (⌈2h/dp⌉ layers: the full support),
//! default dummy particles with the pressure of Adami, Hu & Adams (2012, eq. 27):
//! `p_w = Σ_f (p_f + ρ_f g·x_wf) W_wf / Σ_f W_wf`, clamped at ≥ 0. A wall particle whose
//! extrapolation says it lies beyond the material's free surface (hydrostatic part < 0 and
//! total < 0, e.g. the part of a tank wall above the water) is *dry*: it exerts no pressure
//! force, so it acts like the missing material beyond the free surface rather than like
//! material at p = 0, which would push the surface particles next to a wall down and away
//! from it (this was what set a 3D column at rest moving at its top corners). No-slip walls
//! give the viscous term and the velocity gradient the ghost velocity
//! `v_w = −Σ_f v_f W_wf / Σ_f W_wf` (Adami et al. 2012, eqs. 22–23), which puts the no-slip
//! condition on the wall face. Free-slip and Coulomb-friction walls add no viscous force, no
//! artificial viscosity and no wall shear; EOS (fluid) particles take their pressure force
//! whole, since its component along the wall is the pressure gradient carried by the wall
//! particles' part of the kernel sum (half the weight of a particle next to a side wall), not
//! a shear: projecting it on the wall normal let still water sink along free-slip side walls
//! (RMS speed 0.36 √(g dp) after 1 s in a 1 m × 0.5 m tank at dp 0.025; test
//! `still_water.rs`). Full-stress particles take the normal component of their wall-pair
//! stress force. Friction walls limit the tangential traction to μ × the normal traction.
//! Dynamic boundaries (Crespo et al. 2007) are available as `boundary: "dynamic"`.
//!
//! **Walls in reach** (`numerics.sph.active_walls`, default on; `solver/active.rs`). Wall work
//! is proportional to the contact, not to the terrain: at each neighbour-list build a wall
//! particle is *active* when its cell (cells of edge R/2, R = 2h(1 + skin) the list radius) is
//! within two cells along every axis of a moving particle's cell, which holds every wall
//! particle within R of the material; the skin is the margin for the motion until the next
//! build, when the set is refreshed. Lists are built for the moving and the active particles
//! only; with the symplectic scheme the per-step loops (Adami pressure, pass inputs, ghost
//! velocities, the pass, predictor and corrector, the non-finite check and the time-step
//! maxima) skip the idle walls after the first `Pressure` stage of each build's step: they
//! walk the runs of consecutive busy particles (`runs.rs`; particles are sorted by cell, so
//! the material and the walls in reach of it lie in runs between the idle walls), so an idle
//! wall costs nothing per step, not even a test of its flag. The skin check looks at the
//! moving particles only (walls never move), and one walk over a wall particle's list gives
//! both its Adami pressure and its no-slip ghost velocity (same pairs, weights and order).
//! Exact: an idle wall particle has no moving particle within R, so its list (wall–wall pairs are never kept) is empty and it is in no moving
//! particle's list; every list keeps its order and an idle wall keeps the values an empty list
//! gives it (p = 0, ρ = ρ0, dry; zero ghost velocity; the pass's wall defaults). Run folders are
//! the same byte for byte with the switch off (`tests/active_walls.rs`, 8 scenes in 2D and 3D,
//! VTK of the walls included). With Verlet only the lists are restricted (an idle wall's
//! density still alternates between its two last values there). `summary.json`:
//! `method_report.facts.active_wall_particles` (mean a step, least, most, last; and the wall
//! particles of the scene).
//!
//! **Sleeping** (`numerics.sleep`, default off; the rule is `landslide_core::sleep`, the same
//! for MPM; `solver/sleeping.rs`). A particle whose clock — the time it and its whole
//! neighbour list have been slower than the bound (default the scene's `rest.speed_m_s`) — has
//! reached the hold time (default `rest.hold_time_s`) falls asleep at the next list build or
//! sleep check (every 200 steps): v = 0, and it joins the idle walls in the skipped runs (the
//! `Pressure` stage, the pass, predictor, corrector, the constitutive update; its stress is not
//! smoothed). Its pass inputs are those of the full `Pressure` stage of that step, so its
//! neighbours see a particle at rest with its last density and stress. It wakes in the step
//! after a particle of its list is faster than the bound. Symplectic integrator only.
//! `series.csv`: `sleeping_particles`; VTK: `sleep_clock`; `summary.json`:
//! `method_report.facts.sleeping`. Tests `tests/sleeping.rs` (still water frozen in 2D and 3D,
//! a sliding block unchanged bit for bit, a drop waking a pool, bit-for-bit resume).
//!
//! Elastoplastic (full-stress) particles, and next to walls:
//! * their pairs with wall particles use `(σ_i⁻/ρ_i² + σ_w⁻/ρ_w²)·∇W`: the compressive part of
//!   the particle's own stress and of the wall's stress, extrapolated as in Adami's eq. 27 in
//!   tensor form, `σ_w = Σ_f σ_f W_wf/Σ_f W_wf − (Σ_f ρ_f g·x_wf W_wf/Σ_f W_wf) I`. The particle's
//!   own term then cancels over a full support as in the interior and a wall never pulls.
//!   Pressures only (`−(p_i + p_w)`) left σ_yy ≠ −p unbalanced: the block of `incline-block-2d`
//!   was pulled into the floor; σ_i with tension pulled mediterranean-2d's toe into the seabed;
//! * slip and friction walls enter the velocity gradient with the mirror ghost velocity of the
//!   particle when it approaches them (`v_i − v_g = 2 min(v_i·n, 0) n`: impermeable, no wall
//!   shear, no tension from a wall the material leaves);
//! * their volume stays m/ρ0 (no continuity update): the volumetric state is in the stress;
//! * a particle whose same-material kernel support `Σ_j V_j W_ij` is below 0.4 (a flat free
//!   surface has 0.5) has left the body and carries σ = 0 (a free clod);
//! * their kernel correction B⁻¹ is applied only where det B ≥ 0.5 (`pass::MIN_CORRECTION_DET`;
//!   free-surface particles get the uncorrected gradient, conjugate to the force sum; EOS laws
//!   keep the correction down to det B = 1e-3);
//! * defaults for soil scenes: artificial viscosity α = 0.1 (Bui et al. 2008) and stress
//!   smoothing every step.
//!
//! Every moving particle (any law) has a kinematic wall contact after each step: one found
//! behind a wall face is put back on it and loses its velocity into the wall, the tangential
//! part friction-limited as in the MPM grid contact (counted in the run report as
//! `kinematic_wall_contacts`). The pair forces keep particles off the faces; this guarantees it
//! where they cannot (an elastoplastic toe in tension, a 3D Bingham front on a heightfield).
//!
//! # Periodic direction
//! `numerics.sph.periodic: {"axis": a, "min": .., "max": ..}` (default none) makes the scene
//! repeat along one axis: the cell list adds the images of particles within the support of
//! either end (`CellList::neighbour_list_periodic`), every pair separation is the minimum image,
//! positions are wrapped into `[min, max)` after each step, and wall particles outside one
//! period are dropped (put `min`, `max` on multiples of dp). The period must hold two kernel
//! supports. A wrap moves a particle by the period without motion, so the solver keeps the
//! potential energy of its wraps, `Σ m g·Δx`, and the driver's energy check and `energy.csv`
//! add it back: they see the unwrapped, dissipating flow (`tests/periodic_energy.rs`).
//!
//! # Time stepping
//! Symplectic (default, two force passes a step) or Verlet (one pass). `dt = CFL·min(√(h/|a|),
//! h/(c0 + max μ_ij))`, CFL 0.2, and `dt ≤ 0.125 h² ρ/η` for the viscous term. Regularised
//! viscoplastic laws have a huge zero-rate viscosity (μ + τy m); the apparent viscosity is
//! capped at `η_cap = viscosity_cap_factor · 0.125 ρ0 h c0/CFL`, the viscosity whose viscous
//! bound equals the acoustic one, so lab-scale runs never step slower than the acoustic
//! bound. Above the cap the "plug" is a very viscous fluid (strain rates below τy/η_cap),
//! which the Bingham channel test checks is below its plug-detection threshold.
//!
//! **Stress predictor** (`numerics.sph.stress_predictor`, default off; `Sph::predict_stress`).
//! The symplectic scheme evaluates its second pass at the half step, x^{n+½} and ρ^{n+½}, but
//! by default with the stress of the start of the step σ^n, updated to σ^{n+1} only after it
//! (`Constitutive`). The stress of an elastoplastic law is a configuration variable like x and
//! ρ; lagging it by half a step multiplies the energy of an elastic mode of frequency ω by
//! 1 + (ω dt)²/2 every step. With the switch the first pass also returns the velocity
//! gradient, the stress and plastic state are moved to `σ^{n+½} = σ^n + ½dt σ̇(L^n)` (same
//! law, same return mapping) before the second pass, and the constitutive stage restarts from
//! the saved σ^n to `σ^{n+1} = σ^n + dt σ̇(L^{n+½})` (midpoint rule). Measured
//! (`tests/stress_predictor.rs`, free–free elastic bar, no artificial stress, no smoothing,
//! ten periods): E_max/E(0) 2.3·10⁵ lagged, 1.0000 predicted. On the soil scenes it is not an
//! over-run fix (granular collapse a = 1 at dp 0.01 / 0.005: ΔL/L0 1.591 / 1.752 lagged,
//! 1.513 / 1.786 predicted; submerged-column-2d at dp 0.01: runout 0.265 → 0.282 m), and the
//! defaults' stress smoothing already damps the elastic modes it would fix, so it stays off
//! until the soil cases are re-recorded with it; cost: one more constitutive update and an
//! artificial-stress stage a step (≈ 14 % of a step's wall time). The over-run candidates
//! measured with and beside it: `crates/sph/GRANULAR_RESULTS.md`.
//!
//! # Determinism and performance
//! Every pass is a gather over a per-particle neighbour list in a fixed order; reductions are
//! order-free maxima, so results are bit-identical for any thread count (tested).
//!
//! Measured (2D dam break `benchmarks/cases/dam-break-2d.json`, dp 0.01, 25 134 particles with
//! walls, Verlet): 2.18 M particle-steps per CPU-second on one thread
//! (`RAYON_NUM_THREADS=1 /usr/bin/time -v cargo run --release -p landslide-sph --example
//! profile_dam_break -- 0.01 verlet 300`: 7.54 M particle-steps in 3.46 s user time). The
//! criterion bench `cargo bench -p landslide-sph --bench step` (1 and 2 threads side by side)
//! was run only on a machine loaded by other jobs (1.24 / 1.33 M particle-steps/s wall clock at
//! 1 / 2 threads), so the 2-thread target of 4.5 M particle-steps/s is not yet demonstrated.
//! Memory: 437 B a particle of solver heap (`Sph::heap_bytes`), peak RSS 817 B a particle at
//! 90 234 particles (dp 0.005). Details and all commands: `crates/sph/README.md`.

pub mod estimate;
pub mod kernel;
pub mod numerics;
pub mod pass;
pub mod pore;
pub(crate) mod runs;
pub mod solver;
pub mod stress;
pub mod walls;

pub use kernel::{Kernel, KernelKind};
pub use numerics::{BoundaryModel, DensityDiffusion, Integrator, SphNumerics};
pub use solver::{Sph, Stage};
