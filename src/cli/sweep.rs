//! `tiedarch sweep`: every combination of models, speeds, strip lengths and `--set`
//! values, in parallel, one row per case.

use super::choices::{choice, parse_choice, parse_list, parse_range};
use super::shards::{Part, ShardArgs, ShardSet, part, shards_of, write_shard};
use super::{out, print_json, write_output};
use clap::Args;
use tiedarch::analyses::sweep::{self, Case, Row, Speed, Variant};
use tiedarch::error::{Error, InputError};
use tiedarch::loads::moving_strip::MassModel;
use tiedarch::progress::Progress;
use tiedarch::scenario::Scenario;
use tiedarch::shard::{self, ShardFile};
use tiedarch::solvers::transient::Integration;

#[derive(Args)]
pub struct SweepArgs {
    #[command(flatten)]
    cases: SweepFlags,
    /// Write the rows to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    csv: Option<std::path::PathBuf>,
    /// Print the rows as a JSON array.
    #[arg(long)]
    json: bool,
    /// A study file (TOML: scenario, models, speeds, strip lengths and the `[set]` axes)
    /// in place of the case flags.
    #[arg(long, value_name = "FILE.toml", conflicts_with_all = ["scenario", "models", "theta", "speed", "kmh", "lp_ratio", "sets", "integration"])]
    study: Option<std::path::PathBuf>,
    /// Write 0 for every passage's wall time (wall_s), the one output that differs
    /// between two runs of the same cases, so outputs compare byte for byte.
    #[arg(long)]
    no_wall_time: bool,
    #[command(flatten)]
    shard: ShardArgs,
}

/// The sweep's case flags, from the command line or from a study file (`--study`).
#[derive(Args, Clone)]
struct SweepFlags {
    /// Built-in scenario name or TOML path.
    #[arg(long, default_value = "paper-300")]
    scenario: String,
    /// Models, comma-separated.
    #[arg(long, default_value = "mfm,sa,nsa", value_delimiter = ',', ignore_case = true, value_parser = choice::<MassModel>())]
    models: Vec<MassModel>,
    /// ϑ range A:B:STEP (inclusive) or a comma list.
    #[arg(long)]
    theta: Option<String>,
    /// Speed range in m/s, A:B:STEP or a list.
    #[arg(long)]
    speed: Option<String>,
    /// Speed range in km/h, A:B:STEP or a list.
    #[arg(long)]
    kmh: Option<String>,
    /// Strip lengths L_p/L, a comma list.
    #[arg(long)]
    lp_ratio: Option<String>,
    /// Override a key with one value or a comma list of values (repeatable).
    #[arg(long = "set", value_name = "KEY=V1,V2")]
    sets: Vec<String>,
    /// Time integration: reduced, linearised or nonlinear (as for `run`).
    #[arg(long, value_enum, default_value_t = Integration::Reduced)]
    integration: Integration,
}

impl SweepFlags {
    /// A study file's values as the flags they stand for (`tiedarch::study`).
    fn of_study(path: &std::path::Path) -> Result<Self, InputError> {
        let study = tiedarch::study::Study::read(path)?;
        let text = |v: &Option<tiedarch::study::Values>| v.as_ref().map(|v| v.text());
        let models = text(&study.models).unwrap_or_else(|| "mfm,sa,nsa".into());
        Ok(Self {
            scenario: study.scenario.clone().unwrap_or_else(|| "paper-300".into()),
            models: models
                .split(',')
                .map(|m| parse_choice("--models", m))
                .collect::<Result<_, _>>()?,
            theta: text(&study.theta),
            speed: text(&study.speed),
            kmh: text(&study.kmh),
            lp_ratio: text(&study.lp_ratio),
            sets: study.sets(),
            integration: study.integration.unwrap_or(Integration::Reduced),
        })
    }

    /// The speeds of the one speed flag given.
    fn speeds(&self) -> Result<Vec<Speed>, InputError> {
        Ok(match (&self.theta, &self.speed, &self.kmh) {
            (Some(t), None, None) => parse_range("--theta", t)?
                .into_iter()
                .map(Speed::Theta)
                .collect(),
            (None, Some(v), None) => parse_range("--speed", v)?
                .into_iter()
                .map(Speed::MetresPerSecond)
                .collect(),
            (None, None, Some(k)) => parse_range("--kmh", k)?
                .into_iter()
                .map(Speed::Kmh)
                .collect(),
            _ => {
                return Err(InputError::invalid(
                    "--theta/--speed/--kmh",
                    "none or several",
                    "exactly one of them",
                ));
            }
        })
    }

    /// The strip lengths (`None`: the scenario's).
    fn strip_lengths(&self) -> Result<Vec<Option<f64>>, InputError> {
        Ok(match &self.lp_ratio {
            Some(l) => parse_list("--lp-ratio", l)?.into_iter().map(Some).collect(),
            None => vec![None],
        })
    }
}

/// The sweep: its rows computed (all, or one shard's into a shard file) or merged, then
/// written as CSV and printed.
pub fn run(args: SweepArgs, merged: Option<ShardSet>) -> Result<(), Error> {
    let flags = match &args.study {
        Some(path) => SweepFlags::of_study(path)?,
        None => args.cases.clone(),
    };
    let speeds = flags.speeds()?;
    let lps = flags.strip_lengths()?;
    let part = part(&args.shard, merged, "shards".into())?;
    let (combos, cases) = sweep_cases(
        &flags.sets,
        &flags.models,
        &speeds,
        &lps,
        flags.integration,
        shards_of(&part),
    )?;
    let scenario = &flags.scenario;
    let hash = sweep_hash(scenario, &combos, &cases, args.no_wall_time)?;
    let rows = match part {
        Part::Whole => {
            let all: Vec<usize> = (0..cases.len()).collect();
            sweep_rows(scenario, &combos, &cases, &all, args.no_wall_time)?
        }
        Part::Merge(set) => ShardFile::rows_of::<Row>(&set, &hash)?,
        Part::Shard(s, dir) => {
            // A case's group is its variant: its dead state and modes on one shard.
            let groups: Vec<usize> = cases.iter().map(|(v, _)| *v).collect();
            let mine = s.cases(&groups);
            let rows = sweep_rows(scenario, &combos, &cases, &mine, args.no_wall_time)?;
            let mut variants: Vec<usize> = mine.iter().map(|&c| groups[c]).collect();
            variants.dedup();
            let what = format!("{} of {} bridge variants", variants.len(), combos.len());
            let total = cases.len();
            let file = ShardFile::new("sweep", &hash, s, total, mine, &rows)?;
            return write_shard(file, &dir, &what);
        }
    };
    if let Some(path) = &args.csv {
        write_output("--csv", path, sweep::csv(&rows))?;
    }
    if args.json {
        print_json(&rows);
    } else {
        print_rows(&rows);
    }
    Ok(())
}

/// The hash of a sweep's case list: every variant's resolved scenario (so a changed
/// scenario file is another list), every case, and whether wall times are written.
fn sweep_hash(
    scenario: &str,
    combos: &[Vec<String>],
    cases: &[SweepCase],
    no_wall_time: bool,
) -> Result<String, Error> {
    let mut text = format!("no_wall_time={no_wall_time}\n");
    for combo in combos {
        let resolved = Scenario::load(scenario, combo)?;
        text += &serde_json::to_string(&resolved).unwrap_or_default();
        text.push('\n');
    }
    for (v, case) in cases {
        text += &format!("{v} {case:?}\n");
    }
    Ok(shard::case_hash("sweep", &text))
}

/// Runs the cases `selected` (indices into `cases`) of a sweep in parallel, with a progress
/// bar on a terminal, building only the variants they use; Ctrl-C stops cleanly and keeps
/// the finished rows. `no_wall_time` writes 0 for the wall times.
fn sweep_rows(
    scenario: &str,
    combos: &[Vec<String>],
    cases: &[SweepCase],
    selected: &[usize],
    no_wall_time: bool,
) -> Result<Vec<Row>, Error> {
    use rayon::prelude::*;
    // Every variant the selected cases use, built and prestressed once.
    let mut used: Vec<usize> = selected.iter().map(|&c| cases[c].0).collect();
    used.sort_unstable();
    used.dedup();
    let built: Vec<Variant> = used
        .par_iter()
        .map(|&v| Variant::with_base_level(scenario, &combos[v]))
        .collect::<Result<_, _>>()?;
    let variant = |v: usize| used.binary_search(&v).map(|i| &built[i]);
    built.par_iter().zip(&used).try_for_each(|(variant, &v)| {
        let of_variant = selected.iter().map(|&c| &cases[c]).filter(|(w, _)| *w == v);
        sweep::prepare(variant, of_variant.map(|(_, case)| (case, None)))
    })?;
    let progress = Progress::on_terminal(selected.len()).interruptible();
    let cancel = || progress.cancelled();
    let results: Vec<Option<Result<Row, Error>>> = progress.map(selected, |&c| {
        let (v, case) = &cases[c];
        if cancel() {
            return None;
        }
        let out = sweep::run_case(variant(*v).ok()?, case, &cancel).map(|(row, _)| row);
        (!cancel()).then_some(out)
    });
    let mut rows = Vec::new();
    for r in results.into_iter().flatten() {
        let mut row = r?;
        if no_wall_time {
            row.wall_s = 0.0;
        }
        rows.push(row);
    }
    if cancel() {
        eprintln!(
            "interrupted: {} of {} cases finished",
            rows.len(),
            selected.len()
        );
    }
    Ok(rows)
}

/// A sweep's case: the index of its variant and the passage.
type SweepCase = (usize, Case);

/// The most cases one sweep process runs (the whole sweep, or one of its shards): 20 000
/// passages take 10 to 20 minutes on the reduced model on 2 cores (0.03 to 0.05 s a later
/// passage of a variant, 0.6 to 1.3 s for each variant's dead state and modes) and hours
/// linearised (about 1.3 s a passage); the paper's whole reproduction is 361.
const MAX_SWEEP_CASES: usize = 20_000;

/// The most bridge variants (`--set` combinations) one sweep process builds: 1 000 dead
/// states with their modes and reduced models take about 10 to 20 minutes on 2 cores.
const MAX_SWEEP_VARIANTS: usize = 1_000;

/// Refuses a study of `variants` bridge variants of `per_variant` passages each (the lists
/// of `flags`) where one process of `shards` would build more than [`MAX_SWEEP_VARIANTS`]
/// variants or run more than [`MAX_SWEEP_CASES`] cases, naming the counts.
pub fn check_case_count(
    flags: &str,
    variants: usize,
    per_variant: usize,
    shards: usize,
) -> Result<(), InputError> {
    let total = variants.saturating_mul(per_variant);
    let per_shard = total.div_ceil(shards.max(1));
    if variants > MAX_SWEEP_VARIANTS.saturating_mul(shards) || per_shard > MAX_SWEEP_CASES {
        return Err(InputError::invalid(
            flags,
            format!("{variants} bridge variants × {per_variant} passages each = {total} cases"),
            format!(
                "at most {MAX_SWEEP_VARIANTS} variants and {MAX_SWEEP_CASES} cases per process (here {shards} shard(s)); split the study with --shard I/N or shorten the lists"
            ),
        ));
    }
    Ok(())
}

/// Every combination of the `--set KEY=V1,V2` lists (a variant each, in order) and the
/// sweep's cases: variants outer, then models, strip lengths and speeds. A study too long
/// for `shards` processes ([`check_case_count`]) is refused before any list is built.
fn sweep_cases(
    sets: &[String],
    models: &[MassModel],
    speeds: &[Speed],
    lps: &[Option<f64>],
    integration: Integration,
    shards: usize,
) -> Result<(Vec<Vec<String>>, Vec<SweepCase>), InputError> {
    let lists = sets
        .iter()
        .map(|set| {
            set.split_once('=')
                .ok_or_else(|| InputError::SetSyntax { arg: set.clone() })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let variants = lists.iter().fold(1_usize, |n, (_, values)| {
        n.saturating_mul(values.split(',').count())
    });
    check_case_count(
        "--set/--models/--theta/--speed/--kmh/--lp-ratio",
        variants,
        models.len() * lps.len() * speeds.len(),
        shards,
    )?;
    let mut combos: Vec<Vec<String>> = vec![Vec::new()];
    for (key, values) in lists {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                values
                    .split(',')
                    .map(move |v| [c.clone(), vec![format!("{key}={}", v.trim())]].concat())
            })
            .collect();
    }
    let cases: Vec<SweepCase> = (0..combos.len())
        .flat_map(|v| {
            models.iter().flat_map(move |&model| {
                lps.iter().flat_map(move |&lp_ratio| {
                    speeds.iter().map(move |&speed| {
                        (
                            v,
                            Case {
                                model,
                                speed,
                                lp_ratio,
                                integration,
                            },
                        )
                    })
                })
            })
        })
        .collect();
    Ok((combos, cases))
}

/// The rows as a table, with a note on the hanger columns.
pub fn print_rows(rows: &[Row]) {
    out!(
        "{:<6} {:>6} {:>8} {:>6} {:>6} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>6} {:>7}",
        "model",
        "theta",
        "c [m/s]",
        "Lp/L",
        "alpha",
        "u3 .50",
        "u3 .75",
        "crown",
        "M2 gird",
        "M2 arch",
        "N hang",
        "dN hang",
        "N each",
        "dN each",
        "steps",
        "wall s"
    );
    let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.3}"));
    for r in rows {
        out!(
            "{:<6} {:>6} {:>8.2} {:>6.2} {:>6.3} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>6} {:>7.3}{}",
            r.model,
            r.theta.map_or("-".into(), |t| format!("{t:.3}")),
            r.speed_mps,
            r.lp_ratio,
            r.alpha,
            f(r.daf.girder_u3_050),
            f(r.daf.girder_u3_075),
            f(r.daf.arch_u3_crown),
            f(r.daf.girder_m2_max),
            f(r.daf.arch_m2_max),
            f(r.daf.hanger_n_max),
            f(r.daf.hanger_dn_max),
            f(r.daf.hanger_n_per_hanger_max),
            f(r.daf.hanger_dn_per_hanger_max),
            r.steps,
            r.wall_s,
            r.message
                .as_ref()
                .map_or(String::new(), |m| format!("  {m}"))
        );
    }
    out!(
        "hangers: N, dN the largest force (total, increment) over all hangers over the largest \
         static one; N each, dN each the largest per-hanger DAF (the paper's Fig. 9)"
    );
}
