//! Studies bigger than one machine: a deterministic split of a case list into shards, the
//! shard files each shard writes, and the checks that a set of them makes one whole run.
//!
//! A case list is split by groups, never within one: a group is the work that shares an
//! expensive first step (a bridge variant's dead-load state and modes in `sweep` and
//! `paper`, a train's quasi-static reference passage in `envelope`), so that step runs on
//! one shard only. Groups go to shards by a balanced greedy on their case counts: the
//! largest group first (ties in list order), each to the shard with the fewest cases so far
//! (ties to the lowest shard). The split depends on the case list alone, so every shard of
//! a job array computes the same split without talking to the others.
//!
//! A shard's file is one JSON object: the program and its version, the command, the hash of
//! the whole case list, the shard `I` of `N`, the case count, the command line that made
//! it, the indices of its cases in the unsharded order, and its rows. `tiedarch merge`
//! refuses a set with a shard missing or given twice, or one made from another case list or
//! by another version, and otherwise re-runs the recorded command with the rows read back
//! in the unsharded order, so the merged outputs are the unsharded run's, byte for byte.

use crate::error::InputError;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The program and version written into every shard file and checked on merge.
pub const PROGRAM: &str = concat!("tiedarch ", env!("CARGO_PKG_VERSION"));

/// The environment variable that gives the shard count beside Kubernetes'
/// `JOB_COMPLETION_INDEX` (an Indexed Job's completions count is not in its pods'
/// environment).
pub const SHARDS_VAR: &str = "TIEDARCH_SHARDS";

/// One shard of a case list: `index` of `count`, 0-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 0-based index, below `count`.
    pub index: usize,
    /// Number of shards, at least 1.
    pub count: usize,
}

impl std::fmt::Display for Shard {
    /// `I/N` with `I` 1-based, as `--shard` takes it.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index + 1, self.count)
    }
}

impl Shard {
    /// Parses `I/N` (1 ≤ I ≤ N, N ≤ 100 000).
    pub fn parse(text: &str) -> Result<Self, InputError> {
        let bad = || {
            InputError::invalid(
                "--shard",
                format!("`{text}`"),
                "I/N with 1 ≤ I ≤ N ≤ 100000 (e.g. 2/3), or env",
            )
        };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let i: usize = i.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if !(1..=n).contains(&i) || n > 100_000 {
            return Err(bad());
        }
        Ok(Self {
            index: i - 1,
            count: n,
        })
    }

    /// The shard of `--shard` (`I/N`, `env` or absent): from the flag, or from the
    /// environment that `lookup` reads (see [`Shard::from_env`]); `None` is the whole run.
    /// Returns the shard with where it came from.
    pub fn resolve(
        flag: Option<&str>,
        lookup: &dyn Fn(&str) -> Option<String>,
    ) -> Result<Option<(Self, String)>, InputError> {
        match flag.map(str::trim) {
            Some("env") => match Self::from_env(lookup)? {
                Some(found) => Ok(Some(found)),
                None => Err(InputError::invalid(
                    "--shard",
                    "env",
                    format!(
                        "env where SLURM_ARRAY_TASK_ID with SLURM_ARRAY_TASK_COUNT, or JOB_COMPLETION_INDEX with {SHARDS_VAR}, is set (none is); or I/N"
                    ),
                )),
            },
            Some(text) => Ok(Some((Self::parse(text)?, "--shard".to_string()))),
            None => Self::from_env(lookup),
        }
    }

    /// The shard from a Slurm job array (`SLURM_ARRAY_TASK_ID` and `SLURM_ARRAY_TASK_COUNT`,
    /// with `SLURM_ARRAY_TASK_MIN` and `SLURM_ARRAY_TASK_STEP` where set, so an array may
    /// start at 0 or 1 and step) or from a Kubernetes Indexed Job (`JOB_COMPLETION_INDEX`,
    /// 0-based, with the count in [`SHARDS_VAR`]); `None` where neither is set.
    pub fn from_env(
        lookup: &dyn Fn(&str) -> Option<String>,
    ) -> Result<Option<(Self, String)>, InputError> {
        let number = |key: &str| -> Result<Option<usize>, InputError> {
            lookup(key)
                .map(|v| {
                    v.trim().parse::<usize>().map_err(|_| {
                        InputError::invalid(key, format!("`{v}`"), "a whole number ≥ 0")
                    })
                })
                .transpose()
        };
        if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
            let count = number("SLURM_ARRAY_TASK_COUNT")?.ok_or_else(|| {
                InputError::invalid(
                    "SLURM_ARRAY_TASK_COUNT",
                    "unset",
                    "the array's task count (set by sbatch --array, beside SLURM_ARRAY_TASK_ID)",
                )
            })?;
            let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let step = number("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
            let offset = id.checked_sub(min).filter(|o| o % step == 0);
            let index = offset.map(|o| o / step).filter(|&i| i < count);
            let index = index.ok_or_else(|| {
                InputError::invalid(
                    "SLURM_ARRAY_TASK_ID",
                    id,
                    format!(
                        "an id of the array SLURM_ARRAY_TASK_MIN = {min}, step {step}, {count} tasks (ids {min} … {})",
                        min + step * count.saturating_sub(1)
                    ),
                )
            })?;
            return Ok(Some((
                Self { index, count },
                format!("SLURM_ARRAY_TASK_ID={id}"),
            )));
        }
        if let Some(index) = number("JOB_COMPLETION_INDEX")? {
            let count = number(SHARDS_VAR)?.ok_or_else(|| {
                InputError::invalid(
                    SHARDS_VAR,
                    "unset",
                    "the Indexed Job's completions count, beside JOB_COMPLETION_INDEX",
                )
            })?;
            if index >= count {
                return Err(InputError::invalid(
                    "JOB_COMPLETION_INDEX",
                    index,
                    format!("an index below {SHARDS_VAR} = {count}"),
                ));
            }
            return Ok(Some((
                Self { index, count },
                format!("JOB_COMPLETION_INDEX={index}"),
            )));
        }
        Ok(None)
    }

    /// The cases of this shard, in list order, given the group of every case (groups
    /// numbered from 0): whole groups, split by [`assign`].
    pub fn cases(&self, group_of_case: &[usize]) -> Vec<usize> {
        let groups = group_of_case.iter().max().map_or(0, |g| g + 1);
        let mut sizes = vec![0; groups];
        for &g in group_of_case {
            sizes[g] += 1;
        }
        let shard_of_group = assign(&sizes, self.count);
        (0..group_of_case.len())
            .filter(|&c| shard_of_group[group_of_case[c]] == self.index)
            .collect()
    }
}

/// The shard (0-based) of every group, by a balanced greedy on the groups' sizes: the
/// largest group first (ties in list order), each to the shard with the fewest cases so far
/// (ties to the lowest index).
pub fn assign(sizes: &[usize], shards: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..sizes.len()).collect();
    order.sort_by_key(|&g| std::cmp::Reverse(sizes[g]));
    let mut load = vec![0_usize; shards.max(1)];
    let mut shard_of = vec![0; sizes.len()];
    for g in order {
        let lightest = (0..load.len()).min_by_key(|&s| (load[s], s)).unwrap_or(0);
        shard_of[g] = lightest;
        load[lightest] += sizes[g];
    }
    shard_of
}

/// The group of every item: items with equal keys share a group, groups numbered in order
/// of first appearance.
pub fn groups_of<K: PartialEq>(keys: &[K]) -> Vec<usize> {
    let mut seen: Vec<&K> = Vec::new();
    keys.iter()
        .map(|k| match seen.iter().position(|s| *s == k) {
            Some(g) => g,
            None => {
                seen.push(k);
                seen.len() - 1
            }
        })
        .collect()
}

/// A shard's file (see the module's documentation).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ShardFile {
    /// [`PROGRAM`] of the run that wrote it.
    pub program: String,
    /// The subcommand: `sweep`, `envelope` or `paper`.
    pub command: String,
    /// The hash of the whole case list (every shard of one run has the same).
    pub cases: String,
    /// This shard, 1-based.
    pub shard: usize,
    /// Number of shards.
    pub shards: usize,
    /// Cases in the whole list.
    pub total: usize,
    /// The command line after the program name, as given (the merge re-runs it).
    pub args: Vec<String>,
    /// This shard's cases, indices into the whole list, ascending.
    pub indices: Vec<usize>,
    /// One row per index, in the same order.
    pub rows: serde_json::Value,
}

impl ShardFile {
    /// A shard file of this program for `rows` (one per index).
    pub fn new(
        command: &str,
        cases: &str,
        shard: Shard,
        total: usize,
        indices: Vec<usize>,
        rows: &impl Serialize,
    ) -> Result<Self, InputError> {
        let rows = serde_json::to_value(rows).map_err(|e| {
            InputError::invalid("shard rows", command, format!("rows serde can write ({e})"))
        })?;
        Ok(Self {
            program: PROGRAM.to_string(),
            command: command.to_string(),
            cases: cases.to_string(),
            shard: shard.index + 1,
            shards: shard.count,
            total,
            args: std::env::args().skip(1).collect(),
            indices,
            rows,
        })
    }

    /// `COMMAND-CASES-I-of-N.json`: shards of one run side by side, of other runs apart.
    pub fn file_name(&self) -> String {
        format!(
            "{}-{}-{}-of-{}.json",
            self.command,
            &self.cases[..self.cases.len().min(8)],
            self.shard,
            self.shards
        )
    }

    /// Writes the file into `dir` (created if missing) through a temporary file renamed
    /// into place, so a shard file is whole or absent. Returns its path.
    pub fn write(&self, dir: &Path) -> Result<PathBuf, InputError> {
        let bad = |e: std::io::Error| {
            InputError::invalid(
                "--shard-dir",
                dir.display(),
                format!("a writable folder ({e})"),
            )
        };
        std::fs::create_dir_all(dir).map_err(bad)?;
        let path = dir.join(self.file_name());
        let partial = dir.join(format!(".{}.partial", self.file_name()));
        let text = serde_json::to_string(self).map_err(|e| {
            InputError::invalid("--shard-dir", dir.display(), format!("JSON ({e})"))
        })?;
        std::fs::write(&partial, text).map_err(bad)?;
        std::fs::rename(&partial, &path).map_err(bad)?;
        Ok(path)
    }

    /// Reads a shard file.
    pub fn read(path: &Path) -> Result<Self, InputError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            InputError::invalid(
                "merge",
                path.display(),
                format!("a readable shard file ({e})"),
            )
        })?;
        serde_json::from_str(&text).map_err(|e| {
            InputError::invalid(
                "merge",
                path.display(),
                format!("a shard file written by `--shard` ({e})"),
            )
        })
    }

    /// The rows of a complete, checked set (see [`check_set`]) in the unsharded order.
    /// `cases` is the hash of the case list the merging command builds: a set made from
    /// another one (a changed scenario or study file) is refused.
    pub fn rows_of<T: DeserializeOwned>(
        set: &[(PathBuf, ShardFile)],
        cases: &str,
    ) -> Result<Vec<T>, InputError> {
        let total = set.first().map_or(0, |(_, f)| f.total);
        let mut rows: Vec<Option<T>> = (0..total).map(|_| None).collect();
        for (path, file) in set {
            if file.cases != cases {
                return Err(InputError::ShardSet {
                    files: path.display().to_string(),
                    problem: format!(
                        "it was made from another case list (cases {}, the command line it records now gives {cases}: a scenario or study file changed since?)",
                        file.cases
                    ),
                });
            }
            let read: Vec<T> =
                serde_json::from_value(file.rows.clone()).map_err(|e| InputError::ShardSet {
                    files: path.display().to_string(),
                    problem: format!("its rows are not {} rows ({e})", file.command),
                })?;
            if read.len() != file.indices.len() {
                return Err(InputError::ShardSet {
                    files: path.display().to_string(),
                    problem: format!("{} rows for {} cases", read.len(), file.indices.len()),
                });
            }
            for (i, row) in file.indices.iter().zip(read) {
                match rows.get_mut(*i) {
                    Some(slot @ None) => *slot = Some(row),
                    _ => {
                        return Err(InputError::ShardSet {
                            files: path.display().to_string(),
                            problem: format!(
                                "case {i} is outside the list of {total} or in two shards"
                            ),
                        });
                    }
                }
            }
        }
        let missing = rows.iter().filter(|r| r.is_none()).count();
        if missing > 0 {
            return Err(InputError::ShardSet {
                files: files(set),
                problem: format!("{missing} of {total} cases are in no shard"),
            });
        }
        Ok(rows.into_iter().flatten().collect())
    }
}

fn files(set: &[(PathBuf, ShardFile)]) -> String {
    set.iter()
        .map(|(p, _)| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The shard files named by `paths` (files, or folders whose `*.json` files are read).
pub fn read_set(paths: &[PathBuf]) -> Result<Vec<(PathBuf, ShardFile)>, InputError> {
    let mut found = Vec::new();
    for path in paths {
        if path.is_dir() {
            let entries = std::fs::read_dir(path).map_err(|e| {
                InputError::invalid("merge", path.display(), format!("a readable folder ({e})"))
            })?;
            let mut inside: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "json"))
                // A write under way or one a crash left is not a shard file.
                .filter(|p| !crate::atomic_file::is_temporary(p))
                .collect();
            inside.sort();
            found.extend(inside);
        } else {
            found.push(path.clone());
        }
    }
    if found.is_empty() {
        return Err(InputError::invalid(
            "merge",
            files_of(paths),
            "shard files, or folders holding them",
        ));
    }
    found
        .into_iter()
        .map(|p| ShardFile::read(&p).map(|f| (p, f)))
        .collect()
}

fn files_of(paths: &[PathBuf]) -> String {
    paths
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// Checks that a set of shard files makes one whole run: made by this program version, of
/// one command and one case list, every shard 1 … N exactly once.
pub fn check_set(set: &[(PathBuf, ShardFile)]) -> Result<(), InputError> {
    let Some((first_path, first)) = set.first() else {
        return Err(InputError::invalid(
            "merge",
            "none",
            "at least one shard file",
        ));
    };
    for (path, file) in set {
        let problem = if file.program != PROGRAM {
            Some(format!(
                "it was made by {} (this is {PROGRAM}); rerun its shard with this program",
                file.program
            ))
        } else if file.command != first.command || file.cases != first.cases {
            Some(format!(
                "it is a shard of another run ({} cases {}) than {} ({} cases {})",
                file.command,
                file.cases,
                first_path.display(),
                first.command,
                first.cases
            ))
        } else if file.shards != first.shards || file.total != first.total {
            Some(format!(
                "it is shard {}/{} of {} cases, {} is {}/{} of {}",
                file.shard,
                file.shards,
                file.total,
                first_path.display(),
                first.shard,
                first.shards,
                first.total
            ))
        } else {
            None
        };
        if let Some(problem) = problem {
            return Err(InputError::ShardSet {
                files: path.display().to_string(),
                problem,
            });
        }
    }
    let n = first.shards;
    for shard in 1..=n {
        let with: Vec<&PathBuf> = set
            .iter()
            .filter(|(_, f)| f.shard == shard)
            .map(|(p, _)| p)
            .collect();
        match with.len() {
            1 => {}
            0 => {
                return Err(InputError::ShardSet {
                    files: files(set),
                    problem: format!(
                        "shard {shard}/{n} is missing (every shard 1 … {n} is needed once)"
                    ),
                });
            }
            _ => {
                return Err(InputError::ShardSet {
                    files: with
                        .iter()
                        .map(|p| p.display().to_string())
                        .collect::<Vec<_>>()
                        .join(", "),
                    problem: format!("shard {shard}/{n} is given {} times", with.len()),
                });
            }
        }
    }
    if let Some((path, f)) = set.iter().find(|(_, f)| f.shard == 0 || f.shard > n) {
        return Err(InputError::ShardSet {
            files: path.display().to_string(),
            problem: format!("shard {} is outside 1 … {n}", f.shard),
        });
    }
    Ok(())
}

/// The FNV-1a hash of a case list's canonical text, prefixed by the command and [`PROGRAM`].
pub fn case_hash(command: &str, text: &str) -> String {
    hash(&format!("{PROGRAM}|{command}|{text}"))
}

/// FNV-1a, 64 bits: a stable file name for a cache key.
pub fn hash(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let pairs: Vec<(String, String)> = pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |key| pairs.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone())
    }

    #[test]
    fn a_flag_or_the_environment_gives_the_shard() {
        let none = env(&[]);
        assert_eq!(Shard::resolve(None, &none).unwrap(), None);
        let (s, _) = Shard::resolve(Some("2/3"), &none).unwrap().unwrap();
        assert_eq!((s.index, s.count), (1, 3));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
            assert!(Shard::resolve(Some(bad), &none).is_err(), "{bad}");
        }
        assert!(Shard::resolve(Some("env"), &none).is_err());
        // Slurm arrays starting at 1 and at 0, and a stepped one.
        let one = env(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
        ]);
        let (s, from) = Shard::resolve(None, &one).unwrap().unwrap();
        assert_eq!((s.index, s.count), (2, 3));
        assert_eq!(from, "SLURM_ARRAY_TASK_ID=3");
        let zero = env(&[
            ("SLURM_ARRAY_TASK_ID", "0"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ]);
        assert_eq!(
            Shard::resolve(Some("env"), &zero).unwrap().unwrap().0.index,
            0
        );
        let stepped = env(&[
            ("SLURM_ARRAY_TASK_ID", "14"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
            ("SLURM_ARRAY_TASK_MIN", "10"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
        ]);
        assert_eq!(Shard::resolve(None, &stepped).unwrap().unwrap().0.index, 2);
        let outside = env(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ]);
        assert!(Shard::resolve(None, &outside).is_err());
        // Kubernetes: the index and the count this program documents.
        let k8s = env(&[("JOB_COMPLETION_INDEX", "1"), (SHARDS_VAR, "4")]);
        assert_eq!(
            Shard::resolve(None, &k8s).unwrap().unwrap().0,
            Shard { index: 1, count: 4 }
        );
        let no_count = env(&[("JOB_COMPLETION_INDEX", "1")]);
        let e = Shard::resolve(None, &no_count).unwrap_err().to_string();
        assert!(e.contains(SHARDS_VAR), "{e}");
        // The flag wins over the environment.
        assert_eq!(
            Shard::resolve(Some("1/2"), &k8s).unwrap().unwrap().0.count,
            2
        );
    }

    #[test]
    fn groups_stay_whole_and_shards_balance() {
        // Five variants of 4, 4, 2, 2 and 1 cases over 2 shards: 4+2+1 and 4+2.
        let sizes = [4, 4, 2, 2, 1];
        assert_eq!(assign(&sizes, 2), vec![0, 1, 0, 1, 0]);
        let group_of_case: Vec<usize> = sizes
            .iter()
            .enumerate()
            .flat_map(|(g, &n)| std::iter::repeat_n(g, n))
            .collect();
        let shards: Vec<Vec<usize>> = (0..3)
            .map(|index| Shard { index, count: 3 }.cases(&group_of_case))
            .collect();
        let mut all: Vec<usize> = shards.concat();
        all.sort();
        assert_eq!(all, (0..group_of_case.len()).collect::<Vec<_>>());
        for g in 0..sizes.len() {
            let holders = shards
                .iter()
                .filter(|s| s.iter().any(|&c| group_of_case[c] == g))
                .count();
            assert_eq!(holders, 1, "group {g} on {holders} shards");
        }
        assert_eq!(groups_of(&["b", "a", "b", "c"]), vec![0, 1, 0, 2]);
    }

    fn file(shard: usize, shards: usize, cases: &str) -> (PathBuf, ShardFile) {
        let f = ShardFile {
            program: PROGRAM.into(),
            command: "sweep".into(),
            cases: cases.into(),
            shard,
            shards,
            total: 2,
            args: Vec::new(),
            indices: Vec::new(),
            rows: serde_json::Value::Array(Vec::new()),
        };
        (PathBuf::from(format!("s{shard}.json")), f)
    }

    #[test]
    fn incomplete_or_mixed_sets_are_refused() {
        assert!(check_set(&[file(1, 2, "h"), file(2, 2, "h")]).is_ok());
        let missing = check_set(&[file(1, 2, "h")]).unwrap_err().to_string();
        assert!(missing.contains("shard 2/2 is missing"), "{missing}");
        let twice = check_set(&[file(1, 2, "h"), file(1, 2, "h"), file(2, 2, "h")]);
        assert!(twice.unwrap_err().to_string().contains("given 2 times"));
        let foreign = check_set(&[file(1, 2, "h"), file(2, 2, "other")]);
        assert!(foreign.unwrap_err().to_string().contains("another run"));
        let mut old = file(2, 2, "h");
        old.1.program = "tiedarch 0.0.1".into();
        let version = check_set(&[file(1, 2, "h"), old]).unwrap_err().to_string();
        assert!(version.contains("made by tiedarch 0.0.1"), "{version}");
    }
}
