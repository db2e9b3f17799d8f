//! `tiedarch paper`: every study behind the paper's figures and tables, run on paper-300,
//! cached, plotted (PNG + SVG), written as CSV and summarised in one REPORT.md beside the
//! paper's printed numbers.
//!
//! The studies are lists of [`Job`]s (a passage: scenario overrides, model, ϑ, L_p/L,
//! solver). All jobs of all studies are collected, deduplicated, looked up in the cache
//! (`DIR/cache/<hash>.json`, the hash of everything the result depends on) and the missing
//! ones run in parallel (rayon) with one progress bar; the figures are then drawn from the
//! cached outcomes only, so a second run recomputes nothing.

pub mod figures;
pub mod plot;
pub mod report;

use crate::analyses::dynamic_amplification::{Dafs, Distributions};
use crate::analyses::modal::Mode;
use crate::analyses::passage::Peak;
use crate::analyses::sweep::{self, Case, CaseStatus, Speed, Variant};
use crate::atomic_file::write_atomically;
use crate::error::{Error, InputError, Instability, SolverError};
use crate::loads::moving_strip::MassModel;
use crate::scenario::Scenario;
use crate::shard::hash;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// Bump when a change of the code changes results (part of every cache key, with the
/// crate version).
pub const CACHE_SCHEMA: u32 = 8;

pub use crate::solvers::transient::Integration;

/// What `tiedarch paper` was asked to do.
#[derive(Debug, Clone)]
pub struct Options {
    /// Output folder.
    pub out: PathBuf,
    /// Coarse grids and mesh (CI).
    pub quick: bool,
    /// Integration of every passage.
    pub solver: Integration,
    /// Integration of the Fig. 5 and Fig. 6 passages (where the paper's nonlinearity matters).
    pub solver_fig5: Integration,
    /// Show a progress bar (on a terminal).
    pub progress: bool,
    /// Run nothing: draw from the cache only (missing passages are left out and counted).
    pub cache_only: bool,
}

/// One passage: everything its result depends on besides the code.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    /// Scenario overrides (`key=value`), sorted.
    pub sets: Vec<String>,
    /// Moving-load model.
    pub model: MassModel,
    /// ϑ of eq. 13.
    pub theta: f64,
    /// L_p / L.
    pub lp_ratio: f64,
    /// Integration.
    pub solver: Integration,
    /// Keep the time histories (Fig. 6).
    pub history: bool,
}

impl Job {
    /// The case it runs.
    fn case(&self) -> Case {
        Case {
            model: self.model,
            speed: Speed::Theta(self.theta),
            lp_ratio: Some(self.lp_ratio),
            integration: self.solver,
        }
    }

    /// A job; `sets` are sorted so that the same variant has one key.
    pub fn new(
        sets: &[String],
        model: MassModel,
        theta: f64,
        lp_ratio: f64,
        solver: Integration,
    ) -> Self {
        let mut sets = sets.to_vec();
        sets.sort();
        Self {
            sets,
            model,
            theta: (theta * 1e6).round() / 1e6,
            lp_ratio,
            solver,
            history: false,
        }
    }

    /// The cache key: the resolved scenario (every value, defaults included), model, speed,
    /// strip, solver, crate version and cache schema.
    pub fn key(&self, scenario: &str) -> Result<String, Error> {
        let s = Scenario::load(scenario, &self.sets)?;
        let json = serde_json::to_string(&s).unwrap_or_default();
        Ok(format!(
            "tiedarch {} schema {}|{}|model={}|theta={:.6}|lp={:.6}|solver={}",
            env!("CARGO_PKG_VERSION"),
            CACHE_SCHEMA,
            json,
            self.model.name(),
            self.theta,
            self.lp_ratio,
            self.solver.name()
        ))
    }
}

/// Time histories at X1/L = 0.75 (and 0.5) with their quasi-static reference.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Trace {
    /// Time, s.
    pub t: Vec<f64>,
    /// Girder U3 at X1/L = 0.75, m.
    pub u075: Vec<f64>,
    /// Girder acceleration at X1/L = 0.75, m/s².
    pub a075: Vec<f64>,
    /// Quasi-static U3 at X1/L = 0.75, m (empty where the run diverged).
    pub u075_static: Vec<f64>,
}

/// A passage's cached result.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Outcome {
    /// The full cache key.
    pub key: String,
    /// Scenario overrides.
    pub sets: Vec<String>,
    /// Model name.
    pub model: String,
    /// ϑ.
    pub theta: f64,
    /// α = c / (2 f1 L).
    pub alpha: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// L_p / L.
    pub lp_ratio: f64,
    /// Integration name.
    pub solver: String,
    /// First vertical frequency of the variant, Hz.
    pub f1_hz: f64,
    /// Whether the run diverged.
    pub diverged: bool,
    /// Whether the passage was past the moving mass's stability limit with the whole span
    /// loaded, and so not run ([`crate::analyses::sweep::Row::status`] `unstable`).
    #[serde(default)]
    pub unstable: bool,
    /// That limit as ϑ (strips with the centripetal term).
    #[serde(default)]
    pub stability_limit_theta: Option<f64>,
    /// Why the passage could not be run at all (the variant's dead-load state or modes
    /// failed, or its quasi-static reference): no result. The words are in
    /// [`Self::message`].
    pub failed: Option<Failure>,
    /// The time it stopped, s (diverged runs).
    pub diverged_at_s: Option<f64>,
    /// Why it stopped.
    pub message: Option<String>,
    /// Steps taken.
    pub steps: usize,
    /// Time step, s.
    pub dt_s: f64,
    /// Wall time of the passage, s.
    pub wall_s: f64,
    /// DAFs (empty when diverged).
    pub daf: Dafs,
    /// Spectral peaks of the acceleration at X1/L = 0.75.
    pub peaks: Vec<Peak>,
    /// DAF distributions.
    pub distributions: Option<Distributions>,
    /// Time histories (Fig. 6 jobs).
    pub trace: Option<Trace>,
}

/// Why a passage could not be run at all, typed: the report's findings and the panels'
/// notes read it (the words are the outcome's `message`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Failure {
    /// The variant's dead-load state is not a stable equilibrium, and why.
    Unstable(Instability),
    /// Anything else.
    Other,
}

impl Failure {
    /// The failure of the error `e`.
    pub fn of(e: &Error) -> Self {
        match e {
            Error::Solver(SolverError::Unstable { detail, .. }) => Self::Unstable(detail.clone()),
            _ => Self::Other,
        }
    }
}

/// The cached outcomes by job, and the base variant (for the modes).
pub struct Results {
    /// Outcomes by cache key.
    pub outcomes: HashMap<String, Outcome>,
    /// Keys of the jobs, for look-up.
    keys: Vec<(Job, String)>,
    /// The paper-300 variant of the run (its modes and geometry, Fig. 4).
    pub base: Variant,
    /// Passages run this time (not from the cache).
    pub computed: usize,
    /// Total passages.
    pub total: usize,
    /// Passages neither cached nor run (`cache_only`).
    pub missing: usize,
}

impl Results {
    /// The outcome of a job.
    pub fn get(&self, job: &Job) -> Option<&Outcome> {
        self.keys
            .iter()
            .find(|(j, _)| {
                j.sets == job.sets
                    && j.model == job.model
                    && (j.theta - job.theta).abs() < 1e-9
                    && (j.lp_ratio - job.lp_ratio).abs() < 1e-9
                    && j.solver == job.solver
            })
            .and_then(|(_, k)| self.outcomes.get(k))
    }
}

fn io_error(path: &Path, e: std::io::Error) -> Error {
    InputError::invalid("--out", path.display(), format!("a writable folder ({e})")).into()
}

fn outcome(job: &Job, key: String, variant: &Variant) -> Result<Outcome, Error> {
    let (row, result) = sweep::run_case(variant, &job.case(), &|| false)?;
    let diverged = result.diverged.is_some();
    let trace = job.history.then(|| Trace {
        t: result.history.iter().map(|s| s.time).collect(),
        u075: result.history.iter().map(|s| s.girder_u3_075).collect(),
        a075: result.history.iter().map(|s| s.girder_a3_075).collect(),
        u075_static: result.reference.iter().map(|s| s.girder_u3_075).collect(),
    });
    Ok(Outcome {
        key,
        sets: job.sets.clone(),
        model: job.model.name().to_string(),
        theta: job.theta,
        alpha: row.alpha,
        speed_mps: row.speed_mps,
        lp_ratio: row.lp_ratio,
        solver: job.solver.name().to_string(),
        f1_hz: variant.facts.first_vertical_hz,
        diverged,
        unstable: row.status == CaseStatus::Unstable,
        stability_limit_theta: row.stability_limit_theta,
        failed: None,
        diverged_at_s: diverged.then(|| result.history.last().map_or(0.0, |s| s.time)),
        message: row.message,
        steps: row.steps,
        dt_s: row.dt_s,
        wall_s: row.wall_s,
        daf: row.daf,
        peaks: row.peaks,
        distributions: result.distributions,
        trace,
    })
}

/// The outcome of a passage that could not be run.
fn failed(job: &Job, key: String, e: &Error) -> Outcome {
    Outcome {
        key,
        sets: job.sets.clone(),
        model: job.model.name().to_string(),
        theta: job.theta,
        alpha: 0.0,
        speed_mps: 0.0,
        lp_ratio: job.lp_ratio,
        solver: job.solver.name().to_string(),
        f1_hz: 0.0,
        diverged: false,
        unstable: false,
        stability_limit_theta: None,
        failed: Some(Failure::of(e)),
        diverged_at_s: None,
        message: Some(e.to_string()),
        steps: 0,
        dt_s: 0.0,
        wall_s: 0.0,
        daf: Dafs::default(),
        peaks: Vec::new(),
        distributions: None,
        trace: job.history.then(Trace::default),
    }
}

/// Reads the cache entry of `key` from `file`: `Ok(None)` where there is none, the outcome
/// where the file parses and holds that key, and otherwise what is wrong with it (the
/// caller recomputes the passage; an entry is never trusted on its file name alone).
pub fn read_cache_entry(file: &Path, key: &str) -> Result<Option<Outcome>, String> {
    match std::fs::read_to_string(file) {
        Ok(text) => parse_cache_entry(&text, key).map(Some),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(format!("unreadable: {e}")),
    }
}

/// Parses a cache entry's text: the outcome where it is a whole entry of `key`, else what
/// is wrong with it.
pub fn parse_cache_entry(text: &str, key: &str) -> Result<Outcome, String> {
    let outcome: Outcome =
        serde_json::from_str(text).map_err(|e| format!("not a cache entry: {e}"))?;
    if outcome.key != key {
        return Err("it holds another passage's key".to_string());
    }
    Ok(outcome)
}

/// The scenario of every study of the paper.
const SCENARIO: &str = "paper-300";

/// A job with its cache key.
type Keyed = (Job, String);

/// The unique passages of `jobs` with their cache keys (the same passage asked with and
/// without histories is one, with), and every job with its key.
fn keyed(scenario: &str, jobs: &[Job]) -> Result<(Vec<Keyed>, Vec<Keyed>), Error> {
    let mut unique: Vec<Keyed> = Vec::new();
    let mut all: Vec<Keyed> = Vec::new();
    for job in jobs {
        let key = job.key(scenario)?;
        all.push((job.clone(), key.clone()));
        match unique.iter_mut().find(|(_, k)| *k == key) {
            Some((j, _)) => j.history |= job.history,
            None => unique.push((job.clone(), key)),
        }
    }
    Ok((unique, all))
}

/// The cache folder `OUT/cache`, created if missing.
fn cache_dir(options: &Options) -> Result<PathBuf, Error> {
    let cache = options.out.join("cache");
    std::fs::create_dir_all(&cache).map_err(|e| io_error(&cache, e))?;
    Ok(cache)
}

/// A job to run: the job, its key and its cache file.
type Todo = (Job, String, PathBuf);

/// The cached outcomes of `jobs`, and the jobs the cache lacks.
fn look_up(
    cache: &Path,
    jobs: &[Keyed],
    cache_only: bool,
) -> (HashMap<String, Outcome>, Vec<Todo>) {
    let mut outcomes = HashMap::new();
    let mut todo = Vec::new();
    for (job, key) in jobs {
        let file = cache.join(format!("{}.json", hash(key)));
        let cached = match read_cache_entry(&file, key) {
            Ok(o) => o.filter(|o| o.trace.is_some() || !job.history),
            Err(why) => {
                let then = if cache_only { "left out" } else { "recomputed" };
                eprintln!(
                    "warning: cache entry {} not used ({why}); the passage is {then}",
                    file.display()
                );
                None
            }
        };
        match cached {
            Some(o) => {
                outcomes.insert(key.clone(), o);
            }
            None => todo.push((job.clone(), key.clone(), file)),
        }
    }
    (outcomes, todo)
}

/// The variants built for a run, by their overrides.
type Variants = BTreeMap<Vec<String>, Result<Variant, Error>>;

/// Builds the variants (build + prestress + modes) of `todo` and of `extra`, runs `todo`
/// in parallel (rayon) with one progress bar and writes every outcome into the cache.
fn compute(
    scenario: &str,
    mut todo: Vec<Todo>,
    extra: &[Vec<String>],
    progress: bool,
) -> (Variants, Vec<Outcome>) {
    use rayon::prelude::*;
    let mut needed: Vec<Vec<String>> = extra.to_vec();
    for (job, _, _) in &todo {
        if !needed.contains(&job.sets) {
            needed.push(job.sets.clone());
        }
    }
    let built: Vec<Result<Variant, Error>> = needed
        .par_iter()
        .map(|sets| Variant::with_base_level(scenario, sets))
        .collect();
    let variants: Variants = needed.into_iter().zip(built).collect();
    // Each variant's highest reduced model first; a failure is the cases' own to report.
    variants.par_iter().for_each(|(sets, variant)| {
        if let Ok(v) = variant {
            let cases: Vec<Case> = todo
                .iter()
                .filter(|(job, _, _)| &job.sets == sets)
                .map(|(job, _, _)| job.case())
                .collect();
            let _ = sweep::prepare(v, cases.iter().map(|c| (c, None)));
        }
    });
    let bar = crate::progress::Progress::new(
        todo.len(),
        progress,
        Some("{bar:40} {pos}/{len} passages, {elapsed} elapsed, eta {eta} {msg}"),
    );
    // Longest first: the full-tangent and slow passages do not end up alone at the end.
    todo.sort_by(|a, b| {
        let w = |j: &Job| (j.solver == Integration::Nonlinear, -(j.theta * 1e3) as i64);
        w(&b.0).cmp(&w(&a.0))
    });
    let done: Vec<Outcome> = bar.map(&todo, |(job, key, file)| {
        let o = match &variants[&job.sets] {
            Ok(v) => outcome(job, key.clone(), v),
            Err(e) => Err(e.clone()),
        }
        .unwrap_or_else(|e| failed(job, key.clone(), &e));
        if let Ok(text) = serde_json::to_string(&o) {
            let _ = write_atomically(file, text);
        }
        o
    });
    (variants, done)
}

/// Runs (or reads from the cache) every job, in parallel, with a progress bar.
pub fn run_jobs(scenario: &str, jobs: &[Job], options: &Options) -> Result<Results, Error> {
    let cache = cache_dir(options)?;
    let (unique, all) = keyed(scenario, jobs)?;
    let (mut outcomes, mut todo) = look_up(&cache, &unique, options.cache_only);
    let missing = if options.cache_only {
        std::mem::take(&mut todo).len()
    } else {
        0
    };
    // The base variant too: its modes and geometry are Fig. 4.
    let (variants, done) = compute(scenario, todo, &[Vec::new()], options.progress);
    let computed = done.len();
    for o in done {
        outcomes.insert(o.key.clone(), o);
    }
    let base = match variants.get(&Vec::new()) {
        Some(Ok(v)) => v.clone(),
        Some(Err(e)) => return Err(e.clone()),
        None => {
            return Err(InputError::invalid("--scenario", scenario, "a tied-arch scenario").into());
        }
    };
    Ok(Results {
        outcomes,
        total: unique.len(),
        keys: all,
        base,
        computed,
        missing,
    })
}

/// The paper's case list as a sharded run sees it.
#[derive(Debug, Clone)]
pub struct CaseList {
    /// The hash of every passage's cache key, in order.
    pub cases: String,
    /// The cache file of every passage (`OUT/cache/<name>`), in order.
    pub files: Vec<String>,
    /// The passages not in the cache.
    pub missing: usize,
}

/// The paper's passages of `options` (their hash, cache files, and how many the cache
/// lacks), with the variant of each passage (its overrides) as its shard group.
fn case_list(options: &Options) -> Result<(CaseList, Vec<Keyed>, Vec<usize>), Error> {
    let cache = cache_dir(options)?;
    let (unique, _) = keyed(SCENARIO, &figures::Plan::new(options).jobs())?;
    let keys: Vec<&str> = unique.iter().map(|(_, k)| k.as_str()).collect();
    let (_, todo) = look_up(&cache, &unique, options.cache_only);
    let groups = crate::shard::groups_of(&unique.iter().map(|(j, _)| &j.sets).collect::<Vec<_>>());
    let list = CaseList {
        cases: crate::shard::case_hash("paper", &keys.join("\n")),
        files: keys.iter().map(|k| format!("{}.json", hash(k))).collect(),
        missing: todo.len(),
    };
    Ok((list, unique, groups))
}

/// The paper's case list of `options` and how much of it the cache holds.
pub fn cases(options: &Options) -> Result<CaseList, Error> {
    case_list(options).map(|(list, _, _)| list)
}

/// Runs one shard of the paper's passages into the shared cache `OUT/cache` (those already
/// there are kept): whole variants, so a variant's dead-load state and modes are built on
/// one shard only; no figures, no report. Returns the case list, this shard's passages
/// (indices into it) and how many were computed now.
pub fn run_shard(
    options: &Options,
    shard: crate::shard::Shard,
) -> Result<(CaseList, Vec<usize>, usize), Error> {
    let (list, unique, groups) = case_list(options)?;
    let mine = shard.cases(&groups);
    let selected: Vec<Keyed> = mine.iter().map(|&i| unique[i].clone()).collect();
    let (_, todo) = look_up(&cache_dir(options)?, &selected, false);
    let (_, done) = compute(SCENARIO, todo, &[], options.progress);
    Ok((list, mine, done.len()))
}

/// The modes of the base variant (Fig. 4).
pub fn base_modes(results: &Results) -> &[Mode] {
    &results.base.facts.modes
}

/// Runs every study, draws every figure and writes REPORT.md. Returns the report's path.
pub fn reproduce(options: &Options) -> Result<PathBuf, Error> {
    let start = web_time::Instant::now();
    let plan = figures::Plan::new(options);
    let jobs = plan.jobs();
    std::fs::create_dir_all(&options.out).map_err(|e| io_error(&options.out, e))?;
    plot::register_font();
    let results = run_jobs(SCENARIO, &jobs, options)?;
    let compute_s = start.elapsed().as_secs_f64();
    let drawn = figures::draw_all(&plan, &results, &options.out)?;
    let path = options.out.join("REPORT.md");
    let text = report::write(
        &plan,
        &results,
        &drawn,
        compute_s,
        start.elapsed().as_secs_f64(),
    );
    write_atomically(&path, text).map_err(|e| io_error(&path, e))?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cache_keys_separate_every_input() {
        let base = Job::new(&[], MassModel::Mfm, 0.38, 1.0, Integration::Linearised);
        let key = |j: &Job| j.key("paper-300").unwrap();
        let k0 = key(&base);
        // Overrides in any order are the same variant; a default given explicitly too.
        let a = Job::new(
            &["bridge.eps_f=0.15".into(), "bridge.eps_a=1.5".into()],
            MassModel::Mfm,
            0.38,
            1.0,
            Integration::Linearised,
        );
        let b = Job::new(
            &["bridge.eps_a=1.5".into(), "bridge.eps_f=0.15".into()],
            MassModel::Mfm,
            0.38,
            1.0,
            Integration::Linearised,
        );
        assert_eq!(key(&a), key(&b));
        let explicit = Job::new(
            &["bridge.eps_f=0.1".into()],
            MassModel::Mfm,
            0.38,
            1.0,
            Integration::Linearised,
        );
        assert_eq!(key(&explicit), k0);
        for other in [
            a,
            Job::new(&[], MassModel::Sa, 0.38, 1.0, Integration::Linearised),
            Job::new(&[], MassModel::Mfm, 0.57, 1.0, Integration::Linearised),
            Job::new(&[], MassModel::Mfm, 0.38, 0.5, Integration::Linearised),
            Job::new(&[], MassModel::Mfm, 0.38, 1.0, Integration::Nonlinear),
        ] {
            assert_ne!(key(&other), k0);
            assert_ne!(hash(&key(&other)), hash(&k0));
        }
    }

    #[test]
    fn a_figure_is_written_as_png_svg_and_csv() {
        plot::register_font();
        let dir = std::env::temp_dir().join(format!("tiedarch-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut panel = plot::Panel {
            title: "t".into(),
            x_label: "ϑ".into(),
            y_label: "DAF".into(),
            secondary_x: Some(("α".into(), 1.6)),
            ..Default::default()
        };
        panel.series.push(plot::Series::new(
            "MFM",
            plot::model_colour("mfm"),
            plot::Mark::Circles,
            vec![(0.38, 1.7), (0.57, 2.0)],
        ));
        panel.series.push(plot::Series::new(
            "NSA: diverged",
            plot::model_colour("nsa"),
            plot::Mark::DivergedCrosses,
            vec![(0.76, 1.6)],
        ));
        let fig = plot::Figure {
            stem: "t".into(),
            title: "test".into(),
            panels: vec![
                panel.clone(),
                plot::Panel {
                    y_log: true,
                    ..panel
                },
            ],
            cols: 2,
            panel_size: (400, 300),
        };
        fig.write(&dir).unwrap();
        for ext in ["png", "svg", "csv"] {
            assert!(
                std::fs::metadata(dir.join(format!("t.{ext}")))
                    .unwrap()
                    .len()
                    > 100,
                "{ext}"
            );
        }
        let csv = std::fs::read_to_string(dir.join("t.csv")).unwrap();
        assert!(csv.contains("\"MFM\",0.57,2"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_cache_entry_cut_short_or_of_another_key_is_not_used() {
        let dir = std::env::temp_dir().join(format!("tiedarch-cache-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("entry.json");
        assert_eq!(read_cache_entry(&file, "k").map(|o| o.is_none()), Ok(true));
        let job = Job::new(&[], MassModel::Mfm, 0.38, 1.0, Integration::Reduced);
        let e = InputError::invalid("x", 1, "y").into();
        let text = serde_json::to_string(&failed(&job, "k".into(), &e)).unwrap();
        std::fs::write(&file, &text).unwrap();
        assert_eq!(read_cache_entry(&file, "k").unwrap().unwrap().key, "k");
        let other = read_cache_entry(&file, "another").unwrap_err();
        assert!(other.contains("another passage's key"), "{other}");
        std::fs::write(&file, &text[..text.len() / 2]).unwrap();
        let cut = read_cache_entry(&file, "k").unwrap_err();
        assert!(cut.starts_with("not a cache entry"), "{cut}");
        assert!(
            read_cache_entry(&dir, "k")
                .unwrap_err()
                .starts_with("unreadable")
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// Found by the cache property (tests/parsers.rs): serde_json's default float parser
    /// read 998.3419662934555 back as 998.3419662934556, so a figure drawn from the cache
    /// differed in the last place from the run that wrote it (fixed with serde_json's
    /// `float_roundtrip`).
    #[test]
    fn issue14_a_cache_entry_read_a_float_back_one_unit_off() {
        let text = r#"{"key":"k","sets":[],"model":"mfm","theta":998.3419662934555,"alpha":0.0,"speed_mps":0.0,"lp_ratio":1.0,"solver":"modal","f1_hz":0.325,"diverged":false,"failed":null,"diverged_at_s":null,"message":null,"steps":0,"dt_s":0.01,"wall_s":0.5,"daf":{},"peaks":[],"distributions":null,"trace":null}"#;
        let o = parse_cache_entry(text, "k").unwrap();
        assert_eq!(o.theta.to_bits(), 998.3419662934555f64.to_bits());
    }
}
