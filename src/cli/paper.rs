//! `tiedarch paper`: the paper's studies, figures and REPORT.md, whole, one shard, or
//! drawn from a merged set of shards.

use super::out;
use super::shards::{Part, ShardArgs, ShardSet, part, write_shard};
use clap::Args;
use tiedarch::error::{Error, InputError};
use tiedarch::paper;
use tiedarch::shard::ShardFile;
use tiedarch::solvers::transient::Integration;

#[derive(Args)]
pub struct PaperArgs {
    /// Output folder.
    #[arg(long)]
    out: std::path::PathBuf,
    /// Coarse grids and mesh (CI, under a minute).
    #[arg(long)]
    quick: bool,
    /// Integration of the parameter studies (Figs. 10-14).
    #[arg(long, value_enum, default_value_t = Integration::Reduced)]
    solver: Integration,
    /// Integration of Figs. 5-9.
    #[arg(long, value_enum, default_value_t = Integration::Reduced)]
    solver_fig5: Integration,
    /// Run nothing: draw from the cache only.
    #[arg(long)]
    cache_only: bool,
    #[command(flatten)]
    shard: ShardArgs,
}

/// The paper's reproduction: one shard's passages into the cache, or every figure and
/// REPORT.md (after a merge, from the cache alone).
pub fn run(args: PaperArgs, merged: Option<ShardSet>) -> Result<(), Error> {
    use std::io::IsTerminal;
    let start = std::time::Instant::now();
    let mut options = paper::Options {
        out: args.out,
        quick: args.quick,
        solver: args.solver,
        solver_fig5: args.solver_fig5,
        progress: std::io::stderr().is_terminal(),
        cache_only: args.cache_only,
    };
    match part(&args.shard, merged, options.out.join("shards"))? {
        Part::Whole => {}
        Part::Shard(s, dir) => {
            let (list, mine, computed) = paper::run_shard(&options, s)?;
            let files: Vec<&String> = mine.iter().map(|&i| &list.files[i]).collect();
            let cache = options.out.join("cache");
            let what = format!("{computed} computed now into {}", cache.display());
            let total = list.files.len();
            let file = ShardFile::new("paper", &list.cases, s, total, mine, &files)?;
            return write_shard(file, &dir, &what);
        }
        Part::Merge(set) => {
            let list = paper::cases(&options)?;
            ShardFile::rows_of::<String>(&set, &list.cases)?;
            if list.missing > 0 {
                return Err(InputError::ShardSet {
                    files: options.out.join("cache").display().to_string(),
                    problem: format!(
                        "{} of the {} passages of the shards are not in it (written to another --out?)",
                        list.missing,
                        list.files.len()
                    ),
                }
                .into());
            }
            options.cache_only = true;
        }
    }
    let report = paper::reproduce(&options)?;
    out!(
        "wrote {} ({:.1} s)",
        report.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
