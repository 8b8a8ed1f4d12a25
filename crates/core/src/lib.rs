//! Shared core of the landslide workbench: particle store, neighbour search,
//! geometry, scene schema and seeding, the `Solver` seam, the driver, probes and outputs.
//!
//! # Layers
//!
//! Every module uses only modules listed below it, so core has no import loop;
//! `tests/module_layers.rs` reads this block and fails on a `crate::` reference that points
//! up (or on a module missing from it).
//!
//! ```text
//! driver        runs a Solver to a stop: output schedule, rest detector, one failure path
//! output        the run folder: summary.json, series.csv, energy.csv, deposit.csv, VTK
//! solver        the Solver trait each method implements; StepError, MethodReport
//! health        the checks after every step (Monitor), time-step factor warnings
//! probes        the measurements: front, runout, speeds, tracked points, gauges, deposit
//! waves         the wave a slide raises: free-surface profiles η(x, t) and their extremes
//! validate      scene text → SceneFile → a checked Scene<D>, one file per section
//! cost          what a run will cost (memory, steps, output) against the machine's limits
//! seed          the particles of a Scene<D> on the global lattice: bodies, then water
//! nonlocal      the non-local plastic strain of softening laws with an internal length
//! sleep         the sleeping rule both methods apply (numerics.sleep): bounds and clock
//! test_support  hand-built scenes for the unit tests (test builds only)
//! scene         Scene<D>, the validated scene every method runs; SceneError
//! shapes        the lattice points of a body's shape
//! asc           ESRI ASCII grid terrain files → Heightfield
//! overburden    the weight above each particle of its lattice column (geostatic starts)
//! geometry      boxes, the lattice, terrain and walls with signed distance and normal
//! schema        the scene file's serde types (SceneFile and its specs)
//! store         ParticleStore<D>: every particle as a struct of arrays
//! columns       the column registry: every store column declared once
//! phase         Phase: soil, water, boundary, rigid
//! neighbour     cell-list neighbour search
//! stages        StageClock: the timing rule of the methods' stage plans
//! damping       Cundall local damping
//! checkpoint    the checkpoint file: store columns, method state, driver state, identity
//! ```

pub mod asc;
pub mod checkpoint;
pub mod columns;
pub mod cost;
pub mod damping;
pub mod driver;
pub mod geometry;
pub mod health;
pub mod neighbour;
pub mod nonlocal;
pub mod output;
pub mod overburden;
pub mod phase;
pub mod probes;
pub mod scene;
pub mod schema;
pub mod seed;
pub mod shapes;
pub mod sleep;
pub mod solver;
pub mod stages;
pub mod store;
#[cfg(test)]
mod test_support;
pub mod validate;
pub mod waves;

pub use columns::Column;
pub use health::{Check, HealthIssue, HealthLimits};
pub use seed::seed_particles;
pub use solver::{MethodReport, Solver, StepError};
pub use store::{OptionalColumns, ParticleStore, Phase};
pub use validate::{
    load_scene, load_scene_str, parse_scene_str, read_scene_file, AnyScene, SceneSource,
};
