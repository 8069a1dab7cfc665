//! Resuming from the journal: what is done is not run again, a torn
//! last record is run again, and a journal of another sweep is refused.

use crate::common::{self, Grid};
use std::io::Write;
use vehron_sweep::Shard;

fn grid() -> Grid {
    Grid::new(vec![1700.0, 1900.0, 2100.0], vec![0.0, 400.0, 800.0, 1200.0], common::highway(2.0, 1.0))
}

fn journal_lines(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_to_string(dir.join("journal.jsonl")).unwrap().lines().map(String::from).collect()
}

#[test]
fn a_rerun_after_a_torn_journal_runs_only_what_is_missing() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    let id = common::identity("r");
    common::run(&grid(), &whole, &id, 2, Shard::ALL).unwrap();

    // as if killed: 5 of 12 cases journaled, the 6th torn, no tables yet
    let cut = tmp.path().join("cut");
    std::fs::create_dir(&cut).unwrap();
    let lines = journal_lines(&whole);
    let mut f = std::fs::File::create(cut.join("journal.jsonl")).unwrap();
    for l in &lines[..6] {
        writeln!(f, "{l}").unwrap();
    }
    f.write_all(&lines[6].as_bytes()[..40]).unwrap();
    drop(f);
    let report = common::run(&grid(), &cut, &id, 3, Shard::ALL).unwrap();
    assert_eq!((report.resumed, report.ran, report.counts.ok), (5, 7, 12));
    assert!(common::outputs(&cut) == common::outputs(&whole), "a resumed sweep differs from an uninterrupted one");
    assert_eq!(journal_lines(&cut).len(), 13);
}

#[test]
fn a_journal_of_another_sweep_or_version_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("s");
    common::run(&grid(), &dir, &common::identity("one"), 2, Shard::ALL).unwrap();
    let before = common::outputs(&dir);

    let e = common::run(&grid(), &dir, &common::identity("two"), 2, Shard::ALL).unwrap_err();
    assert!(e.message.contains("is the journal of another sweep"), "{e}");
    assert!(e.hint.as_deref().unwrap().contains("another --output"), "{e}");

    let mut id = common::identity("one");
    id.program_version = "9.9.9".into();
    let e = common::run(&grid(), &dir, &id, 2, Shard::ALL).unwrap_err();
    assert!(e.message.contains("written by vehron 0.1.0, this is vehron 9.9.9"), "{e}");

    let e = common::run(&grid(), &dir, &common::identity("one"), 2, Shard { index: 1, count: 2 }).unwrap_err();
    assert!(e.message.contains("shard 0/1 of 12 cases, not of shard 1/2"), "{e}");
    assert!(common::outputs(&dir) == before, "a refused rerun changed the results");
}

#[test]
fn a_damaged_record_in_the_middle_is_refused_with_its_line() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("d");
    common::run(&grid(), &dir, &common::identity("d"), 1, Shard::ALL).unwrap();
    let mut lines = journal_lines(&dir);
    lines[3] = lines[3].replace("\"ok\"", "\"OK\"");
    std::fs::write(dir.join("journal.jsonl"), lines.join("\n") + "\n").unwrap();
    let e = common::run(&grid(), &dir, &common::identity("d"), 1, Shard::ALL).unwrap_err();
    assert!(e.message.ends_with("journal.jsonl:4: a record whose check does not match"), "{e}");
}
