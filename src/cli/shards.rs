//! Studies split over machines: the `--shard` flags, the part of a run they select, the
//! shard files, and `tiedarch merge`.

use super::{Cli, Command, out, run};
use clap::{Args, Parser};
use tiedarch::error::{Error, InputError};
use tiedarch::shard::{self, Shard, ShardFile};

/// How a sweep, envelope or paper run takes part in a study split over machines.
#[derive(Args, Clone)]
pub struct ShardArgs {
    /// Run one shard of the case list, I of N (1 ≤ I ≤ N): whole bridge variants (for
    /// envelope: whole trains) to each shard, its rows into a shard file for `tiedarch
    /// merge`. `env`, or no flag, takes it from a Slurm job array (SLURM_ARRAY_TASK_ID,
    /// SLURM_ARRAY_TASK_COUNT, SLURM_ARRAY_TASK_MIN) or a Kubernetes Indexed Job
    /// (JOB_COMPLETION_INDEX with the count in TIEDARCH_SHARDS) where one is set.
    #[arg(long, value_name = "I/N|env")]
    shard: Option<String>,
    /// Folder of the shard files (default: shards; for paper: OUT/shards).
    #[arg(long, value_name = "DIR")]
    shard_dir: Option<std::path::PathBuf>,
}

/// A set of shard files, checked to make one whole run.
pub type ShardSet = Vec<(std::path::PathBuf, ShardFile)>;

/// How a sweep, envelope or paper run takes part in a sharded study.
pub enum Part {
    /// The whole case list.
    Whole,
    /// One shard: its cases only, into a shard file in the folder.
    Shard(Shard, std::path::PathBuf),
    /// The rows of a checked set of shard files (`tiedarch merge`).
    Merge(ShardSet),
}

/// The part of this run: the merge's set, else the shard of `--shard` or of the
/// environment (said on stderr), else the whole.
pub fn part(
    args: &ShardArgs,
    merged: Option<ShardSet>,
    default_dir: std::path::PathBuf,
) -> Result<Part, InputError> {
    if let Some(set) = merged {
        return Ok(Part::Merge(set));
    }
    let env = |key: &str| std::env::var(key).ok();
    Ok(match Shard::resolve(args.shard.as_deref(), &env)? {
        Some((s, from)) => {
            if from != "--shard" {
                eprintln!("shard {s} from {from}");
            }
            Part::Shard(s, args.shard_dir.clone().unwrap_or(default_dir))
        }
        None => Part::Whole,
    })
}

/// Writes a shard's file into `dir` and says on stdout what it holds (`what`).
pub fn write_shard(file: ShardFile, dir: &std::path::Path, what: &str) -> Result<(), Error> {
    let path = file.write(dir)?;
    out!(
        "shard {}/{}: {} of {} cases ({what}) -> {}",
        file.shard,
        file.shards,
        file.indices.len(),
        file.total,
        path.display()
    );
    Ok(())
}

/// How many processes share a study's cases: a shard's count; a merge computes nothing,
/// so no count is too long for it.
pub fn shards_of(part: &Part) -> usize {
    match part {
        Part::Whole => 1,
        Part::Shard(s, _) => s.count,
        Part::Merge(_) => usize::MAX,
    }
}

/// `tiedarch merge`: a checked set of shard files run through the command line they were
/// made by, which takes their rows in place of computing them.
pub fn merge(files: &[std::path::PathBuf]) -> Result<(), Error> {
    let set = shard::read_set(files)?;
    shard::check_set(&set)?;
    let (path, first) = &set[0];
    let refuse = |problem: String| InputError::ShardSet {
        files: path.display().to_string(),
        problem,
    };
    let argv = std::iter::once("tiedarch".to_string()).chain(first.args.iter().cloned());
    let command = Cli::try_parse_from(argv)
        .map_err(|e| {
            let e = e.to_string();
            refuse(format!(
                "its command line does not parse here: {}",
                e.lines().next().unwrap_or_default()
            ))
        })?
        .command;
    match command {
        Some(c @ (Command::Sweep(_) | Command::Envelope(_) | Command::Paper(_))) => {
            eprintln!(
                "merging {} shards of `tiedarch {}`",
                set.len(),
                first.args.join(" ")
            );
            run(c, Some(set))
        }
        _ => Err(refuse(format!(
            "its command line `{}` is not a sharded sweep, envelope or paper run",
            first.args.join(" ")
        ))
        .into()),
    }
}
