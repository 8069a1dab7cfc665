//! `--shard I/N`: a deterministic part of a sweep for one machine.

/// Shard `index` of `count` (0-based, as Slurm array task ids from 0 and
/// Kubernetes completion indices are). Cases are dealt round-robin, so
/// shards get similar mixes of cheap and expensive cases whatever order
/// the parameters grade in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: u32,
    pub count: u32,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Reads `I/N` with 0 ≤ I < N.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let usage = || format!("`{text}` is not a shard: expected I/N with 0 <= I < N, for example 0/4 (shards are numbered from 0, like Slurm array task ids)");
        let (i, n) = text.split_once('/').ok_or_else(usage)?;
        let (index, count): (u32, u32) = (i.trim().parse().map_err(|_| usage())?, n.trim().parse().map_err(|_| usage())?);
        if count == 0 || index >= count {
            return Err(usage());
        }
        Ok(Shard { index, count })
    }

    pub fn contains(&self, case_index: u64) -> bool {
        case_index % u64::from(self.count) == u64::from(self.index)
    }

    /// How many of `total` cases this shard runs.
    pub fn len_of(&self, total: u64) -> u64 {
        let (n, i) = (u64::from(self.count), u64::from(self.index));
        total / n + u64::from(total % n > i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_cases() {
        for total in [0u64, 1, 7, 100] {
            for count in 1..6 {
                let mut seen = vec![0u32; total as usize];
                for index in 0..count {
                    let s = Shard { index, count };
                    let mine: Vec<u64> = (0..total).filter(|&c| s.contains(c)).collect();
                    assert_eq!(mine.len() as u64, s.len_of(total));
                    mine.iter().for_each(|&c| seen[c as usize] += 1);
                }
                assert!(seen.iter().all(|&k| k == 1), "total {total}, {count} shards: {seen:?}");
            }
        }
    }

    #[test]
    fn bad_shards_are_refused() {
        assert_eq!(Shard::parse("2/4"), Ok(Shard { index: 2, count: 4 }));
        for bad in ["4/4", "1/0", "x/2", "3", "-1/2", ""] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }
}
