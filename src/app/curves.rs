//! The live DAF-versus-ϑ curves: whole passages of the four mass models over the curve's
//! speeds on the reduced model, computed in the background from the moment a bridge or a
//! load is chosen, and dropped (cancelled) when either changes.
//!
//! Each point is a case of `tiedarch::analyses::sweep` (the same [`CaseRun`] as `tiedarch
//! sweep`, so a point is the CLI's row: its stability check, its DAFs). Natively the cases
//! run on threads of their own, each taking the next case that can run from a shared
//! queue, so the points arrive in the curves' order, those on the base level first while
//! one thread builds the highest level; on wasm, where there are no threads, one case at
//! a time is stepped inside the solver's rounds, a budget at a time. The order runs the
//! fastest passages first and spreads the speeds (bit-reversed), so that every curve has
//! its shape after its first few points and fills in from there.

use super::load_choice::LoadChoice;
use super::solver::{CurveProgress, DafPoint};
#[cfg(not(target_arch = "wasm32"))]
use crate::analyses::sweep;
use crate::analyses::sweep::{Case, CaseRun, CaseStatus, Row, Speed, Variant};
use crate::error::Error;
use crate::loads::axle_train::Axle;
use crate::loads::moving_strip::MassModel;
use crate::solvers::transient::{Integration, Recording};
#[cfg(not(target_arch = "wasm32"))]
use std::sync::Arc;
#[cfg(not(target_arch = "wasm32"))]
use std::sync::Mutex;
#[cfg(not(target_arch = "wasm32"))]
use std::sync::atomic::{AtomicBool, Ordering};
#[cfg(not(target_arch = "wasm32"))]
use std::sync::mpsc::{self, Receiver};
use std::time::Duration;
use web_time::Instant;

/// Speeds on each curve.
pub const SPEEDS: usize = 50;

/// The strip's curves: ϑ = 0.02 … 1.0.
pub const STRIP_THETA: (f64, f64) = (0.02, 1.0);

/// A train's curves, km/h: 100 … 420.
pub const TRAIN_KMH: (f64, f64) = (100.0, 420.0);

/// The curves' speeds as the app's ϑ (m/s over `speed_scale`, the speed of ϑ = 1; 1 m/s
/// where the scenario has no eq. 13 scale): [`STRIP_THETA`] for the strip (as α = c /
/// (2 f1 L) without a scale, `per_alpha` m/s each), [`TRAIN_KMH`] for a train; [`SPEEDS`]
/// evenly spaced.
pub fn thetas(load: &LoadChoice, speed_scale: Option<f64>, per_alpha: f64) -> Vec<f64> {
    let (from, to) = match (load, speed_scale) {
        (LoadChoice::Strip, Some(_)) => STRIP_THETA,
        (LoadChoice::Strip, None) => (STRIP_THETA.0 * per_alpha, STRIP_THETA.1 * per_alpha),
        (_, scale) => {
            let s = 3.6 * scale.unwrap_or(1.0);
            (TRAIN_KMH.0 / s, TRAIN_KMH.1 / s)
        }
    };
    (0..SPEEDS)
        .map(|i| from + (to - from) * i as f64 / (SPEEDS - 1) as f64)
        .collect()
}

/// Where the curves start, as a fraction of the speed range: ϑ ≈ 0.3 for the strip, the
/// fastest speed at which every model runs on the base level, the quickest reduced model
/// built (on paper-300; the fastest speeds need the highest cut-off, the slowest the most
/// steps).
pub const START: f64 = 0.28;

/// The order of the cases over `speeds` speeds (ascending) and `models` models: from
/// [`START`] of the range on, the speeds bit-reversed (halves, quarters, …, wrapping
/// round), every model at a speed before the next speed.
pub fn order(speeds: usize, models: usize) -> Vec<(usize, usize)> {
    let bits = usize::BITS - speeds.saturating_sub(1).leading_zeros();
    let start = (START * speeds as f64) as usize;
    (0..1usize << bits)
        .map(|i| {
            i.reverse_bits()
                .checked_shr(usize::BITS - bits)
                .unwrap_or(0)
        })
        .filter(|&i| i < speeds)
        .map(|i| (i + start) % speeds)
        .flat_map(|s| (0..models).map(move |m| (s, m)))
        .collect()
}

/// The curves' models, cheapest first (NSA's convective point terms need the highest
/// cut-off at a speed, 15 c/L).
pub const MODELS: [MassModel; 4] = [
    MassModel::Mfm,
    MassModel::Sa,
    MassModel::NsaC,
    MassModel::Nsa,
];

/// A curve's case: model, speed as ϑ and in m/s.
#[derive(Debug, Clone, Copy)]
struct Point {
    model: MassModel,
    theta: f64,
    speed: f64,
}

impl Point {
    /// Its passage at rest on the reduced model with the scenario's strip length (or the
    /// train), recording the scalar probes alone (the curves plot nothing else).
    fn start(&self, variant: &Variant, axles: Option<&[Axle]>) -> Result<CaseRun, Error> {
        CaseRun::start(variant, &self.case(), axles, Recording::Probes)
    }

    /// Its case: on the reduced model.
    fn case(&self) -> Case {
        Case {
            model: self.model,
            speed: Speed::MetresPerSecond(self.speed),
            lp_ratio: None,
            integration: Integration::Reduced,
        }
    }

    /// The case's row as a curve point (None where it was not run or diverged: the curve
    /// has a gap there).
    fn of(&self, row: &Row) -> Option<DafPoint> {
        (row.status == CaseStatus::Ok).then(|| DafPoint {
            model: self.model,
            theta: self.theta,
            dafs: row.daf.clone(),
        })
    }
}

/// The curves being computed, and the points so far.
pub struct Curves {
    total: usize,
    done: usize,
    job: Job,
}

impl std::fmt::Debug for Curves {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Curves({}/{})", self.done, self.total)
    }
}

/// Who computes them.
enum Job {
    /// Threads of their own, sending finished points.
    #[cfg(not(target_arch = "wasm32"))]
    Threads {
        points: Receiver<(Option<DafPoint>, usize)>,
        cancel: Arc<AtomicBool>,
    },
    /// Stepped in the solver's rounds (the in-frame driver's).
    InFrame {
        variant: Variant,
        axles: Option<Vec<Axle>>,
        cases: Vec<Point>,
        next: usize,
        running: Option<Box<(Point, CaseRun)>>,
    },
}

impl Curves {
    /// Starts the curves of `variant` under the strip or the train `axles` at `thetas`
    /// (`speed_scale` m/s each): on threads of their own where `threaded` (native only),
    /// else stepped by [`Self::poll`].
    pub fn start(
        variant: Variant,
        axles: Option<Vec<Axle>>,
        thetas: &[f64],
        speed_scale: f64,
        threaded: bool,
    ) -> Self {
        let cases: Vec<Point> = order(thetas.len(), MODELS.len())
            .into_iter()
            .map(|(s, m)| Point {
                model: MODELS[m],
                theta: thetas[s],
                speed: thetas[s] * speed_scale,
            })
            .collect();
        let total = cases.len();
        #[cfg(not(target_arch = "wasm32"))]
        if threaded {
            return Self {
                total,
                done: 0,
                job: Self::threads(variant, axles, cases),
            };
        }
        #[cfg(target_arch = "wasm32")]
        let _ = threaded;
        Self {
            total,
            done: 0,
            job: Job::InFrame {
                variant,
                axles,
                cases,
                next: 0,
                running: None,
            },
        }
    }

    /// A thread for every core but one (the passage and the UI keep theirs), at least
    /// two (on two cores the passage thread sleeps between its steps at playback rates,
    /// and a frame of the UI is short), each running the next case [`Queue`] gives it
    /// until none is left or the curves are dropped. The first cases run on the base level
    /// (the first points' level: whichever thread asks first builds it, the others wait,
    /// so that nothing competes with it), all threads side by side; once the
    /// [`FIRST_CASES`] are taken, the thread that asks next builds the highest reduced
    /// model the curves need, so that the levels between are restricted from it rather
    /// than each run Lanczos (a failure is the cases' own to report), while the others
    /// run the rest of the base level's cases.
    #[cfg(not(target_arch = "wasm32"))]
    fn threads(variant: Variant, axles: Option<Vec<Axle>>, cases: Vec<Point>) -> Job {
        let cancel = Arc::new(AtomicBool::new(false));
        let (sender, points) = mpsc::channel();
        let queue = Queue::new(&variant, axles.as_deref(), &cases);
        let shared = Arc::new((variant, axles, cases, queue));
        let threads = std::thread::available_parallelism().map_or(2, |n| n.get().max(3) - 1);
        for i in 0..threads {
            let (shared, cancel, sender) =
                (Arc::clone(&shared), Arc::clone(&cancel), sender.clone());
            let spawned = std::thread::Builder::new()
                .name(format!("tiedarch-curves-{i}"))
                .spawn(move || {
                    let (variant, axles, cases, queue) = &*shared;
                    let stop = || cancel.load(Ordering::Relaxed);
                    while !stop() {
                        let p = match queue.next() {
                            Next::Case(k) => &cases[k],
                            // Builds the highest level, or waits for the thread that
                            // builds it.
                            Next::Prepare => {
                                let curve_cases: Vec<Case> =
                                    cases.iter().map(Point::case).collect();
                                let axles = axles.as_deref();
                                let _ =
                                    sweep::prepare(variant, curve_cases.iter().map(|c| (c, axles)));
                                queue.prepared.store(true, Ordering::Release);
                                continue;
                            }
                            Next::Done => return,
                        };
                        // A case that panics (a bug; its message is printed) ends as a gap,
                        // so the curves' progress still reaches the end.
                        let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                            p.start(variant, axles.as_deref()).and_then(|mut run| {
                                run.run_to_end(&stop)?;
                                run.finish(variant)
                            })
                        }));
                        let found = run
                            .ok()
                            .and_then(Result::ok)
                            .map_or((None, 0), |(row, _)| (p.of(&row), row.steps));
                        if stop() || sender.send(found).is_err() {
                            return;
                        }
                    }
                });
            if spawned.is_err() {
                break;
            }
        }
        Job::Threads { points, cancel }
    }

    /// Takes the points finished since the last call (in-frame: steps the cases first,
    /// for up to `budget` and `max_steps` steps: under a browser's virtual time the clock
    /// stands still within a frame) and appends them to `curve`. Returns whether any case
    /// ended, and the time steps taken (in-frame) or those of the cases that ended
    /// (threads).
    pub fn poll(
        &mut self,
        curve: &mut Vec<DafPoint>,
        budget: Duration,
        max_steps: usize,
    ) -> (bool, usize) {
        let before = self.done;
        let mut steps = 0;
        match &mut self.job {
            #[cfg(not(target_arch = "wasm32"))]
            Job::Threads { points, .. } => {
                let _ = (budget, max_steps);
                for (p, n) in points.try_iter() {
                    self.done += 1;
                    steps += n;
                    curve.extend(p);
                }
            }
            Job::InFrame {
                variant,
                axles,
                cases,
                next,
                running,
            } => {
                let started = Instant::now();
                while started.elapsed() < budget && steps < max_steps {
                    let Some(current) = running.as_mut() else {
                        let Some(&p) = cases.get(*next) else {
                            break;
                        };
                        *next += 1;
                        match p.start(variant, axles.as_deref()) {
                            Ok(run) => *running = Some(Box::new((p, run))),
                            Err(_) => self.done += 1,
                        }
                        continue;
                    };
                    if current.1.step() {
                        steps += 1;
                        continue;
                    }
                    if let Some(ended) = running.take()
                        && let (p, run) = *ended
                        && let Ok((row, _)) = run.finish(variant)
                    {
                        curve.extend(p.of(&row));
                    }
                    self.done += 1;
                }
            }
        }
        (self.done > before, steps)
    }

    /// How far they are (None once every case has ended).
    pub fn progress(&self) -> Option<CurveProgress> {
        (self.done < self.total).then_some(CurveProgress {
            done: self.done,
            total: self.total,
        })
    }
}

/// The cases the curve threads run on the base level, side by side, before one of them
/// builds the highest level: two speeds of every curve, its first points, before the
/// highest level's build competes for the cores (on paper-300's strip the four models'
/// passages at one speed take about 34 CPU-ms, the highest level several hundred).
#[cfg(not(target_arch = "wasm32"))]
const FIRST_CASES: usize = 2 * MODELS.len();

/// The cases not yet taken by the curve threads, in the curves' order, each with the
/// cut-off of the reduced model it runs on ([`sweep::cutoff_hz`]).
#[cfg(not(target_arch = "wasm32"))]
struct Queue {
    left: Mutex<Left>,
    /// The base level's cut-off
    /// ([`ModalFacts::base_cutoff_hz`](crate::analyses::passage::ModalFacts::base_cutoff_hz)).
    base: f64,
    /// Whether the highest level has been built ([`sweep::prepare`]).
    prepared: AtomicBool,
}

/// The queue's cases left, and how far it is.
#[cfg(not(target_arch = "wasm32"))]
#[derive(Default)]
struct Left {
    cases: Vec<(usize, Option<f64>)>,
    /// Cases taken so far.
    taken: usize,
    /// Whether a thread has been told to build the highest level.
    building: bool,
}

/// What a curve thread does next.
#[cfg(not(target_arch = "wasm32"))]
enum Next {
    /// The case of this index.
    Case(usize),
    /// Build the highest level, or wait for the thread that builds it: the
    /// [`FIRST_CASES`] are taken (this thread asks first), or every case left needs a
    /// level above the base.
    Prepare,
    /// Nothing: every case has been taken.
    Done,
}

#[cfg(not(target_arch = "wasm32"))]
impl Queue {
    fn new(variant: &Variant, axles: Option<&[Axle]>, cases: &[Point]) -> Self {
        let cases = cases
            .iter()
            .enumerate()
            .map(|(k, p)| (k, sweep::cutoff_hz(variant, &p.case(), axles)))
            .collect();
        Self {
            left: Mutex::new(Left {
                cases,
                ..Left::default()
            }),
            base: variant.facts.base_cutoff_hz(),
            prepared: AtomicBool::new(false),
        }
    }

    /// The first case left in the curves' order that can run now: on the full model or
    /// the base level (built by its first case), or on any level once the highest is
    /// built; a case above the base before it would run Lanczos of its own.
    fn next(&self) -> Next {
        let mut left = self.left.lock().unwrap_or_else(|e| e.into_inner());
        if left.cases.is_empty() {
            return Next::Done;
        }
        let prepared = self.prepared.load(Ordering::Acquire);
        if !prepared && !left.building && left.taken >= FIRST_CASES {
            left.building = true;
            return Next::Prepare;
        }
        match left
            .cases
            .iter()
            .position(|(_, cutoff)| prepared || cutoff.is_none_or(|c| c <= self.base))
        {
            Some(at) => {
                left.taken += 1;
                Next::Case(left.cases.remove(at).0)
            }
            None => Next::Prepare,
        }
    }
}

impl Drop for Curves {
    fn drop(&mut self) {
        #[cfg(not(target_arch = "wasm32"))]
        if let Job::Threads { cancel, .. } = &self.job {
            cancel.store(true, Ordering::Relaxed);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_order_visits_every_case_once_from_the_start_on() {
        let o = order(50, 4);
        assert_eq!(o.len(), 200);
        let mut seen = o.clone();
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), 200);
        assert_eq!(o[0], (14, 0));
        assert_eq!(order(1, 2), vec![(0, 0), (0, 1)]);
        // Coarse first: the first 8 speeds span the range.
        let first: Vec<usize> = o.iter().step_by(4).take(8).map(|c| c.0).collect();
        assert!(first.iter().any(|&s| s < 10) && first.iter().any(|&s| s > 40));
    }

    #[cfg(not(target_arch = "wasm32"))]
    #[test]
    fn the_queue_runs_the_first_cases_then_tells_one_thread_to_build_the_highest_level() {
        // The base level's cases, one above it, one on the full model.
        let (above, full) = (FIRST_CASES + 2, FIRST_CASES + 3);
        let cases = (0..above)
            .map(|k| (k, Some(4.75)))
            .chain([(above, Some(9.5)), (full, None)])
            .collect();
        let queue = Queue {
            left: Mutex::new(Left {
                cases,
                ..Left::default()
            }),
            base: 4.75,
            prepared: AtomicBool::new(false),
        };
        let next = || match queue.next() {
            Next::Case(k) => Some(k),
            Next::Prepare => None,
            Next::Done => Some(usize::MAX),
        };
        let first: Vec<_> = (0..FIRST_CASES).map(|_| next()).collect();
        assert_eq!(first, (0..FIRST_CASES).map(Some).collect::<Vec<_>>());
        // One thread is told to build; the others go on with what runs now, then wait.
        assert_eq!(next(), None);
        let rest: Vec<_> = (0..4).map(|_| next()).collect();
        assert_eq!(
            rest,
            [Some(FIRST_CASES), Some(FIRST_CASES + 1), Some(full), None]
        );
        queue.prepared.store(true, Ordering::Release);
        assert_eq!((next(), next()), (Some(above), Some(usize::MAX)));
    }

    #[test]
    fn the_strip_speeds_run_from_0_02_to_1() {
        let t = thetas(&LoadChoice::Strip, Some(313.2), 1.0);
        assert_eq!(t.len(), SPEEDS);
        assert!((t[0] - 0.02).abs() < 1e-12 && (t[SPEEDS - 1] - 1.0).abs() < 1e-12);
    }
}
