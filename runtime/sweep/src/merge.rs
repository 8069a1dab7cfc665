//! `vehron sweep merge DIR... --output DIR`: the shards of one sweep,
//! finished on any machines, into the tables a single machine writes.
//!
//! Every shard folder is checked before anything is written: the same
//! spec (sha256) and program version, the same shard count, each shard
//! exactly once, each complete. The rows are read from the shards'
//! journals (lossless) and written in case order, so `results.csv`,
//! `results.parquet` and `sweep.json` equal a single-machine run's byte
//! for byte. The output also gets a journal of all cases, so a rerun of
//! the whole sweep into it finds every case done.

use crate::error::SweepError;
use crate::journal::{self, Entry, Header, JOURNAL_FILE};
use crate::meta::{self, Counts, SweepMeta, SWEEP_FILE};
use crate::run::write_tables;
use crate::shard::Shard;
use std::path::{Path, PathBuf};

/// Merges `dirs` (one per shard, in any order) into `out`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Counts, SweepError> {
    let Some(first_dir) = dirs.first() else {
        return Err(SweepError::input("no shard folders to merge", "name every shard's --output folder: `vehron sweep merge out/shard-* --output out/all`"));
    };
    let metas = dirs.iter().map(|d| meta::read(d)).collect::<Result<Vec<_>, _>>()?;
    let first = &metas[0];
    let count = first.shard.count;
    let mut by_shard: Vec<Option<usize>> = vec![None; count as usize];
    for (k, (m, dir)) in metas.iter().zip(dirs).enumerate() {
        check_same(first, first_dir, m, dir)?;
        if let Some(other) = by_shard[m.shard.index as usize].replace(k) {
            return Err(SweepError::input(format!("{} and {} are both shard {}/{count}", dirs[other].display(), dir.display(), m.shard.index), "give each shard's folder once"));
        }
        if m.counts.ok + m.counts.failed != m.shard.len_of(m.counts.total) {
            return Err(SweepError::input(
                format!("{} holds {} of its {} cases", dir.display(), m.counts.ok + m.counts.failed, m.shard.len_of(m.counts.total)),
                "rerun that shard: it resumes where it stopped",
            ));
        }
    }
    let missing: Vec<String> = by_shard.iter().enumerate().filter(|(_, k)| k.is_none()).map(|(i, _)| format!("{i}/{count}")).collect();
    if !missing.is_empty() {
        return Err(SweepError::input(
            format!("shard {} of this sweep is missing (merging {} folders)", missing.join(", "), dirs.len()),
            "run the missing shards with `--shard I/N` and name their folders too",
        ));
    }

    let mut journals = Vec::with_capacity(dirs.len());
    for (m, dir) in metas.iter().zip(dirs) {
        let path = dir.join(JOURNAL_FILE);
        let scan = journal::scan(&path)?;
        let want = Header { program_version: m.identity.program_version.clone(), spec_sha256: m.spec_sha256.clone(), shard: m.shard, total: m.counts.total, layout: m.layout.clone() };
        if scan.header != want || scan.entries.len() as u64 != m.shard.len_of(m.counts.total) {
            return Err(SweepError::input(format!("{} does not match the {SWEEP_FILE} beside it", path.display()), "rerun that shard into a fresh folder"));
        }
        let mut entries = scan.entries;
        entries.sort_unstable_by_key(|e| e.index);
        journals.push((path, entries));
    }
    // in shard order, so case i is in journals[i mod N]
    let journals: Vec<_> = by_shard.iter().map(|k| journals[k.expect("every shard is there")].clone()).collect();
    prepare_output(out, first)?;
    let counts = write_tables(out, &first.layout, &first.identity, &journals, first.counts.total, Shard::ALL)?;
    write_merged_journal(out, first, &journals)?;
    meta::write(out, &first.identity, Shard::ALL, counts, &first.layout)?;
    Ok(counts)
}

fn check_same(a: &SweepMeta, a_dir: &Path, b: &SweepMeta, b_dir: &Path) -> Result<(), SweepError> {
    let (ad, bd) = (a_dir.display(), b_dir.display());
    if a.identity.program_version != b.identity.program_version {
        return Err(SweepError::input(
            format!("{ad} was written by vehron {} and {bd} by vehron {}", a.identity.program_version, b.identity.program_version),
            "rerun the shards with one version of vehron",
        ));
    }
    if a.spec_sha256 != b.spec_sha256 || a.identity.spec_sha256() != a.spec_sha256 || b.identity.spec_sha256() != b.spec_sha256 {
        return Err(SweepError::input(
            format!("{ad} and {bd} are shards of different sweeps (spec sha256 {} and {})", &a.spec_sha256[..12.min(a.spec_sha256.len())], &b.spec_sha256[..12.min(b.spec_sha256.len())]),
            "merge only the shards of one sweep file with the same inputs",
        ));
    }
    if a.shard.count != b.shard.count || a.counts.total != b.counts.total || a.layout != b.layout {
        return Err(SweepError::input(format!("{ad} is one of {} shards and {bd} one of {}", a.shard.count, b.shard.count), "merge shards cut with the same --shard I/N count"));
    }
    Ok(())
}

/// The output folder may be new, or hold an earlier merge or run of the
/// same sweep (rewritten); another sweep's folder is refused.
fn prepare_output(out: &Path, m: &SweepMeta) -> Result<(), SweepError> {
    if out.join(SWEEP_FILE).exists() {
        let old = meta::read(out)?;
        if old.spec_sha256 != m.spec_sha256 || old.identity.program_version != m.identity.program_version {
            return Err(SweepError::input(format!("{} already holds the results of another sweep", out.display()), "merge into a new folder"));
        }
    } else if out.join(JOURNAL_FILE).exists() {
        return Err(SweepError::input(format!("{} holds an unfinished sweep", out.display()), "merge into a new folder, or finish that sweep first"));
    }
    std::fs::create_dir_all(out).map_err(|e| SweepError::io(out, "create the output folder", &e))
}

/// A journal of every case in index order, written like a run's.
fn write_merged_journal(out: &Path, m: &SweepMeta, journals: &[(PathBuf, Vec<Entry>)]) -> Result<(), SweepError> {
    let header = Header { program_version: m.identity.program_version.clone(), spec_sha256: m.spec_sha256.clone(), shard: Shard::ALL, total: m.counts.total, layout: m.layout.clone() };
    let tmp = out.join(format!(".{JOURNAL_FILE}.partial"));
    let _ = std::fs::remove_file(&tmp);
    let write = || -> Result<(), SweepError> {
        let mut j = journal::Journal::create(&tmp, &header, journal::SyncPolicy::default())?;
        let mut readers = journals.iter().map(|(p, _)| journal::RowReader::open(p)).collect::<Result<Vec<_>, _>>()?;
        // shards are dealt round-robin: case i is in shard i mod N
        let n = journals.len() as u64;
        let mut pos = vec![0usize; journals.len()];
        for i in 0..m.counts.total {
            let s = (i % n) as usize;
            let e = journals[s].1[pos[s]];
            pos[s] += 1;
            let row = readers[s].read(&m.layout, &e)?;
            debug_assert_eq!(row.index, i);
            j.append(&row)?;
        }
        j.commit()
    };
    write().inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })?;
    std::fs::rename(&tmp, out.join(JOURNAL_FILE)).map_err(|e| SweepError::io(&out.join(JOURNAL_FILE), "write", &e))?;
    Ok(())
}
