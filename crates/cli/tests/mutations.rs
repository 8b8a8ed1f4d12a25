//! Hostile input (issue 18 item 7): every shipped scene and an `.asc` terrain mutated more than
//! a thousand ways — dropped fields, wrong types, ±1e308, tiny and negative sizes, wrong
//! vector lengths, unknown names, truncation, non-UTF-8 bytes, huge arrays, huge declared
//! grids — through `landslide check` (everything `run` checks before it starts). Each must end
//! within [`TIMEOUT`] with exit 0 (still a valid scene) or exit 2 and one line `error: FILE: …`;
//! never a panic, a crash or a hang. The outcome table is printed (`--nocapture` shows it).
//!
//! Mutations are drawn by a fixed-seed xorshift generator, so every run tests the same cases.

mod common;

use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Longest a `check` may take (the slowest valid shipped 3D scene takes well under a second).
const TIMEOUT: Duration = Duration::from_secs(30);
/// Mutations per scene file (15 scenes + the asc scene → over 1000 in all).
const PER_SCENE: usize = 70;

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        // xorshift64*
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Every path of a JSON value (objects by key, arrays by index), with the value's kind.
fn paths(v: &Value, at: Vec<Step>, out: &mut Vec<Vec<Step>>) {
    out.push(at.clone());
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let mut p = at.clone();
                p.push(Step::Key(k.clone()));
                paths(x, p, out);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate().take(8) {
                let mut p = at.clone();
                p.push(Step::Index(i));
                paths(x, p, out);
            }
        }
        _ => {}
    }
}

#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

fn at_mut<'a>(v: &'a mut Value, path: &[Step]) -> Option<&'a mut Value> {
    let mut cur = v;
    for s in path {
        cur = match s {
            Step::Key(k) => cur.get_mut(k.as_str())?,
            Step::Index(i) => cur.get_mut(*i)?,
        };
    }
    Some(cur)
}

/// One mutation of the scene text: its kind (for the table) and the bytes to check.
fn mutate(text: &str, rng: &mut Rng) -> (&'static str, Vec<u8>) {
    let v: Value = serde_json::from_str(text).expect("shipped scene parses");
    let mut all = Vec::new();
    paths(&v, Vec::new(), &mut all);
    let path = all[1 + rng.below(all.len() - 1)].clone();
    let mut m = v.clone();
    let kind = rng.below(12);
    let target = at_mut(&mut m, &path).expect("path exists");
    let label = match kind {
        0 => {
            // Drop the field (or the array element).
            let (parent, last) = path.split_at(path.len() - 1);
            match (at_mut(&mut m, parent), &last[0]) {
                (Some(Value::Object(o)), Step::Key(k)) => {
                    o.remove(k);
                }
                (Some(Value::Array(a)), Step::Index(i)) => {
                    a.remove(*i);
                }
                _ => {}
            }
            "dropped field"
        }
        1 => {
            *target =
                [json!("x"), json!(true), json!(null), json!({}), json!([])][rng.below(5)].clone();
            "wrong type"
        }
        2 => {
            *target = json!([1e308, -1e308][rng.below(2)]);
            "±1e308"
        }
        3 => {
            *target = json!([0.0, -1.0, 1e-300, -1e-300][rng.below(4)]);
            "zero, negative, tiny"
        }
        4 => {
            match target {
                Value::Array(a) if rng.below(2) == 0 => {
                    a.push(json!(0.5));
                }
                Value::Array(a) => {
                    a.pop();
                }
                other => *other = json!([1.0, 2.0, 3.0, 4.0]),
            }
            "vector length"
        }
        5 => {
            *target = json!("no-such-name");
            "unknown name"
        }
        6 => {
            // A huge array where one value was.
            *target = Value::Array(vec![json!([0.25, 0.5]); 200_000]);
            "huge array"
        }
        7 => {
            // Huge sizes: the domain, dp or a shape grown by 1e12.
            if let Some(n) = target.as_f64() {
                *target = json!(n * 1e12 + 1e12);
            } else {
                *target = json!(1e12);
            }
            "huge size"
        }
        8 => {
            let bytes = text.as_bytes();
            let cut = rng.below(bytes.len());
            return ("truncated", bytes[..cut].to_vec());
        }
        9 => {
            let mut bytes = text.as_bytes().to_vec();
            let at = rng.below(bytes.len());
            bytes.insert(at, 0xff);
            return ("non-UTF-8 byte", bytes);
        }
        10 => {
            return (
                "text after the object",
                format!("{text}\n{text}").into_bytes(),
            );
        }
        _ => {
            *target = json!(f64::MAX.sqrt() * 1e100);
            "±1e308"
        }
    };
    (label, m.to_string().into_bytes())
}

/// A small 3D scene on an `.asc` terrain (the shipped scenes have none).
const ASC: &str = "ncols 4\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 10\nNODATA_value -9999\n\
                   3 2 1 0\n3 2 1 0\n3 2 1 0\n";

fn asc_scene() -> String {
    json!({
        "name": "asc-slab", "dimension": 3, "gravity": [0.0, 0.0, -9.81], "dp": 2.0,
        "domain": { "min": [-5.0, -5.0, -10.0], "max": [45.0, 35.0, 20.0] },
        "materials": { "soil": { "density": 1800.0, "rheology": { "law": "bingham",
            "yield_stress": 100.0, "viscosity": 10.0, "regularisation": 100.0 } } },
        "bodies": [ { "shape": { "heightfield_layer": { "depth": 2.0,
            "footprint": [[2.0, 2.0], [18.0, 2.0], [18.0, 18.0], [2.0, 18.0]] } },
            "material": "soil", "phase": "soil" } ],
        "boundaries": [ { "geometry": { "asc": { "path": "terrain.asc" } } } ],
        "end_time": 1.0
    })
    .to_string()
}

/// Mutations of the terrain file itself: huge declared grids, truncation, junk.
fn asc_mutations(rng: &mut Rng) -> Vec<(&'static str, String)> {
    let mut out = vec![
        (
            "asc huge grid",
            ASC.replace("ncols 4", "ncols 1000000000000"),
        ),
        ("asc huge grid", ASC.replace("nrows 3", "nrows 99999999999")),
        ("asc bad header", ASC.replace("cellsize 10", "cellsize -1")),
        (
            "asc bad header",
            ASC.replace("cellsize 10", "cellsize 1e308"),
        ),
        (
            "asc bad header",
            ASC.replace("xllcorner 0", "xllcorner NaN"),
        ),
        (
            "asc nodata",
            ASC.replace("3 2 1 0\n3 2 1 0\n3", "3 2 1 0\n3 -9999 1 0\n3"),
        ),
        ("asc junk", ASC.replace("2 1 0\n3 2", "2 x 0\n3 2")),
        ("asc junk", format!("{ASC}5 5 5 5\n")),
    ];
    for _ in 0..22 {
        let cut = rng.below(ASC.len());
        out.push(("asc truncated", ASC[..cut].to_string()));
    }
    out
}

#[derive(Default)]
struct Table {
    /// kind → (inputs, valid: exit 0, clean exit 2 naming a path, clean exit 2 without one).
    rows: BTreeMap<&'static str, [usize; 4]>,
    failures: Vec<String>,
}

fn check(bin: &Path, dir: &Path, file: &Path) -> Result<(i32, String), String> {
    let mut child = Command::new(bin)
        .arg("check")
        .arg(file)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| e.to_string())?;
    // Read stderr as it comes, so a long message cannot block the child on a full pipe.
    let mut pipe = child.stderr.take().expect("piped stderr");
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = std::io::Read::read_to_string(&mut pipe, &mut s);
        s
    });
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().map_err(|e| e.to_string())? {
            let err = reader.join().unwrap_or_default();
            return match status.code() {
                Some(c) => Ok((c, err)),
                None => Err(format!("killed by a signal; stderr: {err}")),
            };
        }
        if started.elapsed() > TIMEOUT {
            let _ = child.kill();
            return Err(format!("no answer within {TIMEOUT:?} (a hang)"));
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn record(table: &Mutex<Table>, kind: &'static str, name: &str, r: Result<(i32, String), String>) {
    let mut t = table.lock().unwrap();
    let row = t.rows.entry(kind).or_default();
    row[0] += 1;
    match r {
        Ok((0, _)) => row[1] += 1,
        Ok((2, err)) => {
            let lines: Vec<&str> = err.lines().collect();
            let clean = lines.len() == 1
                && lines[0].starts_with("error: ")
                && !err.contains("panicked")
                && lines[0].contains(name)
                && lines[0].len() < 2000;
            if !clean {
                t.failures
                    .push(format!("{kind}: {name}: not one clean line: {err}"));
                return;
            }
            // `error: FILE: PATH: message` with a JSON path, or `FILE: (top level): …`.
            let rest = &lines[0]["error: ".len()..];
            let after_file = rest.split_once(": ").map_or("", |x| x.1);
            let has_path = after_file.starts_with("(top level)")
                || after_file
                    .split(": ")
                    .next()
                    .is_some_and(|p| !p.contains(' ') && !p.is_empty());
            let row = t.rows.get_mut(kind).unwrap();
            row[if has_path { 2 } else { 3 }] += 1;
        }
        Ok((code, err)) => t
            .failures
            .push(format!("{kind}: {name}: exit {code}: {err}")),
        Err(e) => t.failures.push(format!("{kind}: {name}: {e}")),
    }
}

#[test]
fn a_thousand_hostile_scenes_end_in_exit_2_with_one_line_or_run() {
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_landslide"));
    let d = common::tmp("mutations");
    let cases_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../benchmarks/cases");
    let mut scenes: Vec<(String, String)> = std::fs::read_dir(&cases_dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.extension().is_some_and(|x| x == "json")
                && !p.file_stem().unwrap().to_str().unwrap().contains('.')
        })
        .map(|p| {
            let name = p.file_stem().unwrap().to_str().unwrap().to_string();
            (name, std::fs::read_to_string(&p).unwrap())
        })
        .collect();
    scenes.sort();
    std::fs::write(d.join("terrain.asc"), ASC).unwrap();
    scenes.push(("asc-slab".into(), asc_scene()));

    let mut rng = Rng(0x5eed_1a4d_511d_e5ee);
    let mut jobs: Vec<(&'static str, PathBuf, String)> = Vec::new();
    for (name, text) in &scenes {
        for k in 0..PER_SCENE {
            let (kind, bytes) = mutate(text, &mut rng);
            let file = format!("{name}-{k:03}.json");
            std::fs::write(d.join(&file), bytes).unwrap();
            jobs.push((kind, d.join(&file), file));
        }
    }
    // The terrain's own mutations, each in its own folder beside the unchanged scene.
    for (k, (kind, asc)) in asc_mutations(&mut rng).into_iter().enumerate() {
        let sub = d.join(format!("asc-{k:02}"));
        std::fs::create_dir_all(&sub).unwrap();
        std::fs::write(sub.join("terrain.asc"), asc).unwrap();
        let file = format!("asc-slab-terrain-{k:02}.json");
        std::fs::write(sub.join(&file), asc_scene()).unwrap();
        jobs.push((kind, sub.join(&file), file));
    }
    assert!(jobs.len() >= 1000, "{} mutations", jobs.len());

    let table = Mutex::new(Table::default());
    let next = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some((kind, file, name)) = jobs.get(k) else {
                    break;
                };
                let r = check(&bin, file.parent().unwrap(), file);
                record(&table, kind, name, r);
            });
        }
    });
    let t = table.into_inner().unwrap();
    println!("| mutation | inputs | still valid (exit 0) | exit 2, one line with its JSON path | exit 2, one line (cost or file) |");
    println!("|---|---|---|---|---|");
    let mut total = [0usize; 4];
    for (kind, row) in &t.rows {
        println!(
            "| {kind} | {} | {} | {} | {} |",
            row[0], row[1], row[2], row[3]
        );
        for i in 0..4 {
            total[i] += row[i];
        }
    }
    println!(
        "| all | {} | {} | {} | {} |",
        total[0], total[1], total[2], total[3]
    );
    assert!(
        t.failures.is_empty(),
        "{} of {} mutations failed:\n{}",
        t.failures.len(),
        jobs.len(),
        t.failures.join("\n")
    );
}
