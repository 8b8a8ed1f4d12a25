//! VTK snapshots: one `.vtu` (XML unstructured grid, base64-encoded binary arrays, UInt64
//! headers, as written by vtkio) per output time, one `Vertex` cell per particle so that
//! ParaView draws them, and a `.pvd` collection listing the files with their times.
//!
//! The point data are the store's columns marked `vtk` in [`crate::columns`], visited in
//! registry order; [`arrays_of`] says what each one becomes (2D runs write z = 0 and zero
//! third components): `id` (UInt32, stable), `material` (UInt16, index into `summary.json`'s
//! `materials`), `phase` (UInt8: 0 soil, 1 water, 2 boundary, 3 rigid), `displacement`
//! (x − x0, 3), `velocity` (3), `speed`, `density`, `pressure`; where the stress column is
//! allocated, `mean_stress` = tr(σ)/3 (tension positive, i.e. −p) and `von_mises` =
//! √(3/2 s:s); where law state is allocated, `plastic_strain` = state[0] (accumulated plastic
//! shear strain); where the water columns are, `pore_pressure` and `water_velocity` (3).

use super::OutputError;
use crate::columns::Column;
use crate::store::ParticleStore;
use landslide_rheology::kinematics::{pressure, von_mises};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, UnstructuredGridPiece, Version,
    VertexNumbers, Vtk,
};

fn pad3<const D: usize>(v: &nalgebra::SVector<f64, D>) -> [f64; 3] {
    let mut out = [0.0; 3];
    for k in 0..D.min(3) {
        out[k] = v[k];
    }
    out
}

fn flat3<const D: usize>(vs: impl Iterator<Item = nalgebra::SVector<f64, D>>) -> Vec<f64> {
    vs.flat_map(|v| pad3(&v)).collect()
}

/// The point-data arrays column `c` contributes to a snapshot (empty when it is not
/// allocated or not shown). Exhaustive: a new column must say what it writes.
pub fn arrays_of<const D: usize>(store: &ParticleStore<D>, c: Column) -> Vec<Attribute> {
    let scalar = |name: &str, v: Vec<f64>| Attribute::generic(name, 1).with_data(v);
    match c {
        Column::Id => vec![Attribute::generic("id", 1).with_data(store.id.clone())],
        Column::Material => {
            vec![Attribute::generic("material", 1).with_data(store.material.clone())]
        }
        Column::Phase => vec![Attribute::generic("phase", 1)
            .with_data(store.phase.iter().map(|&p| p as u8).collect::<Vec<u8>>())],
        // The points themselves.
        Column::Position => Vec::new(),
        Column::InitialPosition => vec![Attribute::generic("displacement", 3).with_data(flat3(
            store
                .position
                .iter()
                .zip(&store.initial_position)
                .map(|(x, x0)| x - x0),
        ))],
        Column::Velocity => vec![
            Attribute::generic("velocity", 3).with_data(flat3(store.velocity.iter().copied())),
            scalar("speed", store.velocity.iter().map(|v| v.norm()).collect()),
        ],
        // Mass and volume follow from density and the seeding spacing; F and the APIC matrix
        // are method internals.
        Column::Mass | Column::Volume | Column::DeformationGradient | Column::Affine => Vec::new(),
        Column::Density => vec![scalar("density", store.density.clone())],
        Column::Pressure => vec![scalar("pressure", store.pressure.clone())],
        Column::Stress => match &store.stress {
            Some(stress) => vec![
                scalar("mean_stress", stress.iter().map(|s| -pressure(s)).collect()),
                scalar("von_mises", stress.iter().map(von_mises).collect()),
            ],
            None => Vec::new(),
        },
        Column::PlasticState => match store.plastic_state_len {
            k if k > 0 && store.plastic_state.is_some() => vec![scalar(
                "plastic_strain",
                (0..store.len()).map(|i| store.state_of(i)[0]).collect(),
            )],
            _ => Vec::new(),
        },
        Column::PorePressure => match &store.pore_pressure {
            Some(p) => vec![scalar("pore_pressure", p.clone())],
            None => Vec::new(),
        },
        Column::Porosity => match &store.porosity {
            Some(n) => vec![scalar("porosity", n.clone())],
            None => Vec::new(),
        },
        Column::WaterVelocity => match &store.water_velocity {
            Some(v) => {
                vec![Attribute::generic("water_velocity", 3).with_data(flat3(v.iter().copied()))]
            }
            None => Vec::new(),
        },
        Column::SleepClock => match &store.sleep_clock {
            Some(c) => vec![scalar("sleep_clock", c.clone())],
            None => Vec::new(),
        },
    }
}

/// Write the store as a `.vtu` file.
pub fn write_snapshot<const D: usize>(
    store: &ParticleStore<D>,
    path: impl AsRef<Path>,
    title: &str,
) -> Result<(), OutputError> {
    let path = path.as_ref();
    let n = store.len();
    let point: Vec<Attribute> = Column::ALL
        .into_iter()
        .filter(|c| c.spec().vtk)
        .flat_map(|c| arrays_of(store, c))
        .collect();
    let piece = UnstructuredGridPiece {
        points: flat3(store.position.iter().copied()).into(),
        cells: Cells {
            cell_verts: VertexNumbers::XML {
                connectivity: (0..n as u64).collect(),
                offsets: (1..=n as u64).collect(),
            },
            types: vec![CellType::Vertex; n],
        },
        data: Attributes {
            point,
            cell: Vec::new(),
        },
    };
    let vtk = Vtk {
        version: Version::new_xml(1, 0),
        title: title.to_string(),
        byte_order: ByteOrder::LittleEndian,
        data: DataSet::inline(piece),
        file_path: None,
    };
    // Into memory first, then written and renamed here: vtkio's own file export does not
    // report a failed flush (a full disk left truncated snapshots behind).
    let mut bytes = Vec::new();
    vtk.write_xml(&mut bytes).map_err(|e| {
        OutputError::new(path, format!("cannot encode VTK file: {}", root_cause(&e)))
    })?;
    let tmp = path.with_extension("vtu.tmp");
    std::fs::write(&tmp, &bytes)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            OutputError::new(path, e)
        })
}

/// The innermost error of a chain as its own message ("No space left on device (os error
/// 28)"), not the outer error's debug form (vtkio's `Xml(Io(Os { code: 28, .. }))`).
fn root_cause(e: &(dyn std::error::Error + 'static)) -> String {
    let mut cur = e;
    while let Some(next) = cur.source() {
        cur = next;
    }
    cur.to_string()
}

/// A snapshot read back: point coordinates and every point-data array as f64.
#[derive(Clone, Debug, Default)]
pub struct Snapshot {
    pub points: Vec<[f64; 3]>,
    /// name → (components, values).
    pub arrays: BTreeMap<String, (usize, Vec<f64>)>,
}

impl Snapshot {
    /// A one-component array.
    pub fn scalar(&self, name: &str) -> Option<&[f64]> {
        self.arrays
            .get(name)
            .filter(|(c, _)| *c == 1)
            .map(|(_, v)| v.as_slice())
    }
}

/// Read a `.vtu` written by [`write_snapshot`] (or any single-piece unstructured grid).
pub fn read_snapshot(path: impl AsRef<Path>) -> Result<Snapshot, OutputError> {
    let path = path.as_ref();
    let bad = |m: String| OutputError::new(path, m);
    let vtk = Vtk::import(path).map_err(|e| bad(format!("cannot read VTK file: {e}")))?;
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        return Err(bad("not an unstructured grid".into()));
    };
    let piece = pieces
        .into_iter()
        .next()
        .ok_or_else(|| bad("no piece".into()))?
        .into_loaded_piece_data(None)
        .map_err(|e| bad(format!("cannot load piece: {e}")))?;
    let xyz: Vec<f64> = piece
        .points
        .cast_into()
        .ok_or_else(|| bad("points are not numeric".into()))?;
    let points = xyz.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let mut arrays = BTreeMap::new();
    for a in piece.data.point {
        if let Attribute::DataArray(da) = a {
            let comps = da.elem.num_comp() as usize;
            let v: Vec<f64> = da
                .data
                .cast_into()
                .ok_or_else(|| bad(format!("array {} is not numeric", da.name)))?;
            arrays.insert(da.name, (comps, v));
        }
    }
    Ok(Snapshot { points, arrays })
}

/// The `.pvd` collection: rewritten after every snapshot so it is valid at any stop.
#[derive(Clone, Debug, Default)]
pub struct Collection {
    /// (time, file path relative to the `.pvd`).
    pub entries: Vec<(f64, String)>,
}

impl Collection {
    pub fn push(&mut self, time: f64, relative_file: impl Into<String>) {
        self.entries.push((time, relative_file.into()));
    }

    pub fn to_xml(&self) -> String {
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (t, f) in &self.entries {
            s.push_str(&format!(
                "    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{f}\"/>\n"
            ));
        }
        s.push_str("  </Collection>\n</VTKFile>\n");
        s
    }

    /// Write the collection to a temporary name and rename it into place (never half a file).
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), OutputError> {
        let path = path.as_ref();
        let tmp = path.with_extension("pvd.tmp");
        std::fs::write(&tmp, self.to_xml())
            .and_then(|()| std::fs::rename(&tmp, path))
            .map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                OutputError::new(path, e)
            })
    }

    /// Read a collection written by [`Collection::write`]; files resolve against its folder.
    pub fn read(path: impl AsRef<Path>) -> Result<Vec<(f64, PathBuf)>, OutputError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| OutputError::new(path, e))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let attr = |line: &str, key: &str| -> Option<String> {
            let start = line.find(&format!("{key}=\""))? + key.len() + 2;
            let end = line[start..].find('"')? + start;
            Some(line[start..end].to_string())
        };
        let mut out = Vec::new();
        for line in text.lines().filter(|l| l.contains("<DataSet")) {
            let t = attr(line, "timestep")
                .and_then(|t| t.parse::<f64>().ok())
                .ok_or_else(|| {
                    OutputError::new(path, format!("bad DataSet entry: {}", line.trim()))
                })?;
            let f = attr(line, "file").ok_or_else(|| {
                OutputError::new(path, format!("bad DataSet entry: {}", line.trim()))
            })?;
            out.push((t, dir.join(f)));
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::{OptionalColumns, Phase};
    use nalgebra::{Matrix3, Vector2};

    #[test]
    fn snapshot_round_trips_through_vtkio() {
        let dir = std::env::temp_dir().join(format!("landslide-vtk-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut s = ParticleStore::<2>::new();
        s.allocate_optional(OptionalColumns {
            stress: true,
            plastic_state_len: 2,
            ..Default::default()
        });
        s.push(
            Vector2::new(0.0, 0.5),
            Vector2::new(3.0, 4.0),
            1.0,
            1000.0,
            1,
            Phase::Soil,
        );
        s.push(
            Vector2::new(1.0, 2.0),
            Vector2::zeros(),
            1.0,
            1000.0,
            0,
            Phase::Boundary,
        );
        s.position[0] = Vector2::new(0.25, 0.5);
        s.pressure[0] = 12.5;
        // σ = diag(−3, −6, −9): mean stress −6, von Mises √(3/2·(9+0+9)) = √27.
        s.stress.as_mut().unwrap()[0] =
            Matrix3::from_diagonal(&nalgebra::Vector3::new(-3.0, -6.0, -9.0));
        s.plastic_state.as_mut().unwrap()[0] = 0.125;
        let path = dir.join("snap.vtu");
        write_snapshot(&s, &path, "test").unwrap();
        // The file is VTK XML that ParaView reads: UnstructuredGrid, base64 binary, UInt64 headers.
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("type=\"UnstructuredGrid\""));
        assert!(text.contains("header_type=\"UInt64\""));
        assert!(text.contains("format=\"binary\""));
        let r = read_snapshot(&path).unwrap();
        assert_eq!(r.points, vec![[0.25, 0.5, 0.0], [1.0, 2.0, 0.0]]);
        assert_eq!(r.scalar("id").unwrap(), &[0.0, 1.0]);
        assert_eq!(r.scalar("material").unwrap(), &[1.0, 0.0]);
        assert_eq!(r.scalar("phase").unwrap(), &[0.0, 2.0]);
        assert_eq!(r.scalar("speed").unwrap(), &[5.0, 0.0]);
        assert_eq!(r.scalar("pressure").unwrap(), &[12.5, 0.0]);
        assert_eq!(
            r.arrays["velocity"],
            (3, vec![3.0, 4.0, 0.0, 0.0, 0.0, 0.0])
        );
        assert_eq!(
            r.arrays["displacement"],
            (3, vec![0.25, 0.0, 0.0, 0.0, 0.0, 0.0])
        );
        assert!((r.scalar("mean_stress").unwrap()[0] + 6.0).abs() < 1e-12);
        assert!((r.scalar("von_mises").unwrap()[0] - 27f64.sqrt()).abs() < 1e-12);
        assert_eq!(r.scalar("plastic_strain").unwrap(), &[0.125, 0.0]);

        let mut c = Collection::default();
        c.push(0.0, "vtk/a.vtu");
        c.push(0.1, "vtk/b.vtu");
        let pvd = dir.join("s.pvd");
        c.write(&pvd).unwrap();
        let back = Collection::read(&pvd).unwrap();
        assert_eq!(
            back,
            vec![(0.0, dir.join("vtk/a.vtu")), (0.1, dir.join("vtk/b.vtu"))]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn every_column_marked_vtk_writes_an_array_and_no_other_does() {
        let mut s = ParticleStore::<3>::new();
        for c in Column::optional() {
            s.allocate(c, 2);
        }
        s.push(
            nalgebra::Vector3::zeros(),
            nalgebra::Vector3::zeros(),
            1.0,
            1.0,
            0,
            Phase::Soil,
        );
        for c in Column::ALL {
            // Position is the points, not point data.
            let shown = c.spec().vtk && c != Column::Position;
            assert_eq!(!arrays_of(&s, c).is_empty(), shown, "{c:?}");
        }
    }
}
