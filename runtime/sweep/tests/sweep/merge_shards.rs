//! Shards and merge: the merged folder equals a single machine's.

use crate::common::{self, Grid};
use std::path::PathBuf;
use vehron_sweep::{merge, Shard};

fn grid() -> Grid {
    Grid::new(vec![1700.0, 1900.0, -3.0, 2300.0], vec![0.0, 250.0, 800.0], common::highway(2.0, 1.0))
}

/// Runs the three shards of `grid()` under `root` and returns their folders.
fn shards(root: &std::path::Path, tag: &str) -> Vec<PathBuf> {
    let g = grid();
    (0..3)
        .map(|i| {
            let dir = root.join(format!("{tag}-{i}"));
            let report = common::run(&g, &dir, &common::identity(tag), 2, Shard { index: i, count: 3 }).unwrap();
            assert_eq!(report.counts.shard, 4);
            dir
        })
        .collect()
}

#[test]
fn merged_shards_equal_a_single_run_byte_for_byte() {
    let tmp = tempfile::tempdir().unwrap();
    let single = tmp.path().join("single");
    common::run(&grid(), &single, &common::identity("m"), 2, Shard::ALL).unwrap();
    let mut dirs = shards(tmp.path(), "m");
    // in any order
    dirs.reverse();
    let out = tmp.path().join("merged");
    let counts = merge(&dirs, &out).unwrap();
    assert_eq!((counts.total, counts.ok, counts.failed), (12, 9, 3));
    let (a, b) = (common::outputs(&single), common::outputs(&out));
    assert!(a[0] == b[0], "results.csv differs");
    assert!(a[1] == b[1], "results.parquet differs");
    assert_eq!(String::from_utf8_lossy(&a[2]), String::from_utf8_lossy(&b[2]));
    // a shard's own table has the same columns as the whole sweep's
    let head = |p: &std::path::Path| std::fs::read_to_string(p.join("results.csv")).unwrap().lines().next().unwrap().to_string();
    assert_eq!(head(&dirs[0]), head(&single));
    // the merged folder is a finished sweep: rerunning it runs nothing
    let again = common::run(&grid(), &out, &common::identity("m"), 2, Shard::ALL).unwrap();
    assert_eq!((again.ran, again.resumed), (0, 12));
    assert!(common::outputs(&out) == b);
}

#[test]
fn merge_refuses_missing_duplicate_and_foreign_shards() {
    let tmp = tempfile::tempdir().unwrap();
    let dirs = shards(tmp.path(), "a");
    let err = |dirs: &[PathBuf]| merge(dirs, &tmp.path().join("out")).unwrap_err().to_string();

    let e = err(&dirs[..2]);
    assert!(e.contains("shard 2/3 of this sweep is missing"), "{e}");
    let e = err(&[dirs[0].clone(), dirs[1].clone(), dirs[1].clone()]);
    assert!(e.contains("are both shard 1/3") && e.contains("a-1"), "{e}");

    // a shard of another spec
    let other = tmp.path().join("b-2");
    common::run(&grid(), &other, &common::identity("b"), 1, Shard { index: 2, count: 3 }).unwrap();
    let e = err(&[dirs[0].clone(), dirs[1].clone(), other.clone()]);
    assert!(e.contains("are shards of different sweeps") && e.contains("a-0") && e.contains("b-2"), "{e}");

    // a shard of another program version
    let mut id = common::identity("a");
    id.program_version = "0.2.0".into();
    let newer = tmp.path().join("a-2-newer");
    common::run(&grid(), &newer, &id, 1, Shard { index: 2, count: 3 }).unwrap();
    let e = err(&[dirs[0].clone(), dirs[1].clone(), newer]);
    assert!(e.contains("by vehron 0.1.0") && e.contains("by vehron 0.2.0"), "{e}");

    // an unfinished folder (no sweep.json) and another sweep format
    let unfinished = tmp.path().join("a-2-unfinished");
    std::fs::create_dir(&unfinished).unwrap();
    let e = err(&[dirs[0].clone(), dirs[1].clone(), unfinished]);
    assert!(e.contains("a-2-unfinished has no sweep.json"), "{e}");
    let text = std::fs::read_to_string(dirs[2].join("sweep.json")).unwrap().replacen("\"format_version\": 1", "\"format_version\": 7", 1);
    std::fs::write(dirs[2].join("sweep.json"), text).unwrap();
    let e = err(&dirs);
    assert!(e.contains("sweep format 7") && e.contains("a-2"), "{e}");
    assert!(!tmp.path().join("out").exists(), "a refused merge wrote nothing");
}
