//! Issue 18 item 1: `landslide resume` refuses, in one line with exit 2, a folder without a
//! checkpoint, a checkpoint written by another build, and a damaged checkpoint (truncated,
//! not a checkpoint at all); never a panic.

mod common;

use common::{assert_one_line_error, landslide, tmp, WATER_COLUMN};

#[test]
fn resume_refuses_missing_foreign_and_damaged_checkpoints() {
    let d = tmp("resume-errors");
    std::fs::write(d.join("w.json"), WATER_COLUMN).unwrap();
    let o = landslide(
        &["run", "w.json", "--method", "mpm", "--no-vtk", "--out", "r"],
        &d,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let file = d.join("r").join("checkpoint.bin");
    let good = std::fs::read(&file).expect("a run writes a checkpoint by default");

    std::fs::create_dir_all(d.join("empty")).unwrap();
    let o = landslide(&["resume", "empty"], &d);
    assert_one_line_error(&o, &["empty", "no checkpoint there"]);

    // Another build: the same header with its build string changed (same length).
    let at = good
        .windows(10)
        .position(|w| w == b"landslide ")
        .expect("the build string is in the header");
    let mut foreign = good.clone();
    foreign[at + 8] = b'X';
    std::fs::write(&file, &foreign).unwrap();
    let o = landslide(&["resume", "r"], &d);
    assert_one_line_error(
        &o,
        &["checkpoint.bin", "written by landslidX", "bit for bit"],
    );

    for (what, bytes) in [
        ("truncated", good[..good.len() / 2].to_vec()),
        ("not a checkpoint", b"{\"name\": \"scene\"}".to_vec()),
        ("empty", Vec::new()),
    ] {
        std::fs::write(&file, &bytes).unwrap();
        let o = landslide(&["resume", "r"], &d);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{what}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert_one_line_error(&o, &["checkpoint.bin"]);
    }
}
