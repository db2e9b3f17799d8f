//! Outputs that are whole or absent (issue 14, item 4): a `tiedarch sweep --csv` and a
//! `tiedarch paper` run are interrupted (SIGINT) and killed (SIGKILL) part-way, and every
//! output is then absent, the previous version, or complete; a cache entry that is
//! truncated or holds another key is recomputed with a warning.
//!
//! The signals are sent with the system's `kill` command to the child's pid.

#![cfg(unix)]

use std::collections::BTreeMap;
use std::fs;
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Output, Stdio};
use std::thread::sleep;
use std::time::{Duration, Instant};
use tiedarch::analyses::sweep::CSV_HEADER;
use tiedarch::paper;
use tiedarch::shard;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tiedarch-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn start(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_tiedarch"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts")
}

/// Sends `signal` (`INT`, `KILL`) to the child and waits for it.
fn stop(child: Child, signal: &str) -> Output {
    let sent = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .expect("kill runs");
    // The child may have finished just before: then there was nothing left to signal.
    let out = child.wait_with_output().unwrap();
    assert!(
        sent.success() || out.status.code().is_some(),
        "kill -{signal} failed"
    );
    out
}

fn killed_by(status: ExitStatus, signal: i32) -> bool {
    status.signal() == Some(signal)
}

const SIGINT: i32 = 2;

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The rows of a whole sweep CSV (header, then lines of as many fields, each ended by a
/// newline), or why it is not one.
fn sweep_rows(text: &str) -> Result<usize, String> {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    if lines.first().map(|h| h.trim_end()) != Some(CSV_HEADER) {
        return Err("no header".into());
    }
    let fields = CSV_HEADER.split(',').count();
    for line in &lines[1..] {
        if !line.ends_with('\n') || line.trim_end().split(',').count() != fields {
            return Err(format!("a partial row: {line:?}"));
        }
    }
    Ok(lines.len() - 1)
}

/// A long sweep (951 modal passages; minutes in a debug build) writing `csv`.
fn long_sweep(csv: &Path) -> Child {
    start(&[
        "sweep",
        "--models",
        "mfm",
        "--theta",
        "0.05:1.0:0.001",
        "--integration",
        "reduced",
        "--csv",
        csv.to_str().unwrap(),
    ])
}
const LONG_SWEEP_CASES: usize = 951;
const PREVIOUS: &str = "the previous version\n";

#[test]
fn a_sweep_stopped_part_way_leaves_its_csv_whole() {
    let dir = scratch("sweep-stopped");
    let csv = dir.join("rows.csv");
    // A finished sweep: every row.
    let out = start(&[
        "sweep",
        "--models",
        "mfm",
        "--theta",
        "0.3:0.5:0.1",
        "--integration",
        "reduced",
        "--csv",
        csv.to_str().unwrap(),
    ])
    .wait_with_output()
    .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(sweep_rows(&fs::read_to_string(&csv).unwrap()), Ok(3));

    // SIGKILL part-way: the previous file stays (or, on a fast machine, the whole one).
    fs::write(&csv, PREVIOUS).unwrap();
    let child = long_sweep(&csv);
    sleep(Duration::from_secs(2));
    let out = stop(child, "KILL");
    let text = fs::read_to_string(&csv).unwrap();
    assert!(
        text == PREVIOUS || sweep_rows(&text) == Ok(LONG_SWEEP_CASES),
        "after SIGKILL ({}): {text:?}",
        out.status
    );

    // SIGINT part-way: Ctrl-C keeps the finished rows, so the file is written then and
    // must hold exactly the rows the sweep says it finished. A signal that arrives before
    // the handler is installed ends the process: the previous file stays, and it is tried
    // again later.
    let mut delay = Duration::from_millis(1500);
    let finished = loop {
        fs::write(&csv, PREVIOUS).unwrap();
        let child = long_sweep(&csv);
        sleep(delay);
        let out = stop(child, "INT");
        let text = fs::read_to_string(&csv).unwrap();
        if killed_by(out.status, SIGINT) {
            assert_eq!(text, PREVIOUS);
            assert!(delay < Duration::from_secs(20), "never past the start");
            delay *= 2;
            continue;
        }
        assert!(out.status.success(), "{}", stderr(&out));
        let message = stderr(&out);
        let rows = sweep_rows(&text).unwrap_or_else(|why| panic!("after SIGINT: {why}"));
        let expected = message
            .split("interrupted: ")
            .nth(1)
            .and_then(|m| m.split(' ').next())
            .map_or(LONG_SWEEP_CASES, |k| k.parse().unwrap());
        assert_eq!(rows, expected, "{message}");
        break rows;
    };
    assert!(finished < LONG_SWEEP_CASES);
    assert_eq!(outputs(&dir).keys().collect::<Vec<_>>(), ["rows.csv"]);
    let _ = fs::remove_dir_all(&dir);
}

/// Every file of an output folder by name (sub-folders such as the cache, and temporary
/// files a killed run left, apart).
fn outputs(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && !temporary(p))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, fs::read(&p).unwrap())
        })
        .collect()
}

/// Whether `path` is a temporary file a killed run left (atomic_file's hidden names).
fn temporary(path: &Path) -> bool {
    path.file_name()
        .is_some_and(|n| n.to_string_lossy().starts_with(".tmp-"))
}

/// The cache entries (temporary files left by a killed run apart).
fn cache_entries(dir: &Path) -> Vec<PathBuf> {
    let mut entries: Vec<PathBuf> = fs::read_dir(dir.join("cache"))
        .map(|d| d.map(|e| e.unwrap().path()).collect())
        .unwrap_or_default();
    entries.retain(|p| p.extension().is_some_and(|e| e == "json") && !temporary(p));
    entries.sort();
    entries
}

/// Checks that every cache entry parses whole and sits under the hash of its own key;
/// returns their number.
fn assert_cache_whole(dir: &Path) -> usize {
    let entries = cache_entries(dir);
    for file in &entries {
        let text = fs::read_to_string(file).unwrap();
        let stem = file.file_stem().unwrap().to_string_lossy().into_owned();
        let key = serde_json::from_str::<serde_json::Value>(&text)
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()))["key"]
            .as_str()
            .unwrap()
            .to_string();
        assert_eq!(shard::hash(&key), stem, "{}", file.display());
        assert!(paper::parse_cache_entry(&text, &key).is_ok());
    }
    entries.len()
}

/// A whole REPORT.md of this folder: as long as `reference` and ending as it ends.
fn report_whole(text: &[u8], reference: &[u8]) -> bool {
    let lines = |t: &[u8]| {
        String::from_utf8_lossy(t)
            .lines()
            .map(String::from)
            .collect::<Vec<_>>()
    };
    let (a, b) = (lines(text), lines(reference));
    a.len() == b.len() && a.last() == b.last() && text.ends_with(b"\n")
}

/// `(passages, computed in this run)` from REPORT.md.
fn report_counts(dir: &Path) -> (usize, usize) {
    let text = fs::read_to_string(dir.join("REPORT.md")).unwrap();
    let number_before = |marker: &str| -> usize {
        let head = &text[..text.find(marker).unwrap()];
        head.rsplit(' ').next().unwrap().parse().unwrap()
    };
    (
        number_before(" passages, "),
        number_before(" computed in this run"),
    )
}

fn paper_run(dir: &Path) -> Child {
    start(&["paper", "--quick", "--out", dir.to_str().unwrap()])
}

#[test]
fn a_paper_run_stopped_part_way_leaves_whole_files_and_a_usable_cache() {
    let dir = scratch("paper-stopped");
    let previous_report = b"the previous report\n".to_vec();
    fs::write(dir.join("REPORT.md"), &previous_report).unwrap();

    // SIGINT while the passages are computed (once a few are cached): the report is the
    // previous one, no figure is there yet, and every cache entry is whole.
    let child = paper_run(&dir);
    let t0 = Instant::now();
    while cache_entries(&dir).len() < 3 && t0.elapsed() < Duration::from_secs(120) {
        sleep(Duration::from_millis(5));
    }
    let out = stop(child, "INT");
    let after = outputs(&dir);
    let kept = assert_cache_whole(&dir);
    if killed_by(out.status, SIGINT) {
        assert_eq!(after.keys().collect::<Vec<_>>(), ["REPORT.md"]);
        assert_eq!(after["REPORT.md"], previous_report);
    }

    // Resumed: the entries kept are used as they are (no warning), the rest computed.
    let out = paper_run(&dir).wait_with_output().unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(!stderr(&out).contains("warning"), "{}", stderr(&out));
    let (passages, computed) = report_counts(&dir);
    assert_eq!(computed, passages - kept);
    assert_eq!(assert_cache_whole(&dir), passages);

    // SIGKILL while the figures and the report are drawn from the cache, at every eighth of
    // a whole run's time: every file is the previous one (the same bytes: the same cache
    // draws the same figures) or, for the report, a whole one. (With plain writes, most of
    // these runs leave a PNG of 0 bytes.)
    let reference = outputs(&dir);
    let t0 = Instant::now();
    let out = paper_run(&dir).wait_with_output().unwrap();
    let whole_run = t0.elapsed();
    assert!(out.status.success(), "{}", stderr(&out));
    for eighth in 1..8 {
        let child = paper_run(&dir);
        sleep(whole_run * eighth / 8);
        let out = stop(child, "KILL");
        for (name, bytes) in outputs(&dir) {
            let old = reference
                .get(&name)
                .unwrap_or_else(|| panic!("{name}: not an output"));
            let whole = name == "REPORT.md" && report_whole(&bytes, old);
            assert!(
                bytes == *old || whole,
                "{name} after SIGKILL at {eighth}/8 of {whole_run:?} ({}): {} bytes, was {}",
                out.status,
                bytes.len(),
                old.len()
            );
        }
        assert_eq!(assert_cache_whole(&dir), passages);
    }

    // A truncated entry and one holding another passage's key: both recomputed, each with
    // a warning that names its file.
    let entries = cache_entries(&dir);
    let (truncated, rekeyed) = (&entries[0], &entries[1]);
    let bytes = fs::read(truncated).unwrap();
    fs::write(truncated, &bytes[..bytes.len() / 2]).unwrap();
    let mut entry: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(rekeyed).unwrap()).unwrap();
    entry["key"] = "another passage".into();
    fs::write(rekeyed, entry.to_string()).unwrap();
    let out = paper_run(&dir).wait_with_output().unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let message = stderr(&out);
    let warnings: Vec<&str> = message
        .lines()
        .filter(|l| l.starts_with("warning: cache entry"))
        .collect();
    assert_eq!(warnings.len(), 2, "{message}");
    for (file, why) in [
        (truncated, "not a cache entry"),
        (rekeyed, "another passage's key"),
    ] {
        let name = file.display().to_string();
        assert!(
            warnings
                .iter()
                .any(|w| w.contains(&name) && w.contains(why) && w.ends_with("is recomputed")),
            "{name}: {message}"
        );
    }
    assert_eq!(report_counts(&dir), (passages, 2));
    assert_eq!(assert_cache_whole(&dir), passages);
    let _ = fs::remove_dir_all(&dir);
}
