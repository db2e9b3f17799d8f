//! Issue 16: a study run as shards in separate processes and merged is the unsharded run,
//! byte for byte; an incomplete or mixed set of shards is refused with exit code 2.
//!
//! The study is small (the `beam` scenario at three mesh densities, two models, two
//! speeds, modal superposition), so the whole file takes seconds in a debug build.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Three bridge variants (mesh densities) × two models × two speeds: 12 cases.
const STUDY: &str = r#"
scenario = "beam"
models = ["mfm", "sa"]
speed = [40, 60]

[set]
"beam.elements" = [8, 10, 12]
"run.method" = "modal"
"#;

/// A fresh folder holding the study file.
fn workdir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tiedarch-sharding-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("study.toml"), STUDY).unwrap();
    dir
}

/// Runs the program in `dir` with `args` and the environment `env` (the test's own
/// Slurm and Kubernetes variables removed, so only `env` can give a shard).
fn tiedarch(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_tiedarch"));
    command.current_dir(dir).args(args);
    for key in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_STEP",
        "JOB_COMPLETION_INDEX",
        "TIEDARCH_SHARDS",
    ] {
        command.env_remove(key);
    }
    command.envs(env.iter().copied());
    command.output().unwrap()
}

fn ok(out: Output) -> Output {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The study's sweep with its outputs: rows to `csv`, JSON on stdout, wall times 0.
fn sweep<'a>(csv: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec![
        "sweep",
        "--study",
        "study.toml",
        "--csv",
        csv,
        "--json",
        "--no-wall-time",
    ];
    args.extend_from_slice(extra);
    args
}

/// The unsharded run's stdout, and the shard files of the three shards run in separate
/// processes into `shards/`.
fn whole_and_shards(dir: &Path) -> (Vec<u8>, Vec<PathBuf>) {
    let whole = ok(tiedarch(dir, &sweep("whole.csv", &[]), &[])).stdout;
    for i in 1..=3 {
        let shard = format!("{i}/3");
        let out = ok(tiedarch(
            dir,
            &sweep("merged.csv", &["--shard", &shard]),
            &[],
        ));
        let said = String::from_utf8_lossy(&out.stdout);
        assert!(
            said.starts_with(&format!("shard {i}/3: 4 of 12 cases")),
            "{said}"
        );
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir.join("shards"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert_eq!(files.len(), 3, "{files:?}");
    (whole, files)
}

fn refused(out: &Output, expect: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(expect), "expected `{expect}` in: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn three_shards_merge_into_the_unsharded_run_byte_for_byte() {
    let dir = workdir("merge");
    let (whole, files) = whole_and_shards(&dir);
    // Each bridge variant lands on one shard only (three variants, three shards).
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        let shard: serde_json::Value = serde_json::from_str(&text).unwrap();
        let rows = shard["rows"].as_array().unwrap();
        assert_eq!(rows.len(), 4, "{}", file.display());
        assert!(
            rows.iter().all(|r| r["sets"] == rows[0]["sets"]),
            "{} holds more than one variant",
            file.display()
        );
    }
    // Issue 14: a shard killed while writing left `.tmp-<pid>-<n>-<name>.json` beside its
    // file, and merge read it as a shard (half a file: not JSON, or a shard given twice).
    let name = files[0].file_name().unwrap().to_string_lossy().into_owned();
    let text = std::fs::read_to_string(&files[0]).unwrap();
    std::fs::write(
        dir.join("shards").join(format!(".tmp-4294967295-0-{name}")),
        &text[..text.len() / 2],
    )
    .unwrap();
    let merged = ok(tiedarch(&dir, &["merge", "shards"], &[])).stdout;
    assert_eq!(
        std::fs::read(dir.join("merged.csv")).unwrap(),
        std::fs::read(dir.join("whole.csv")).unwrap(),
        "merged CSV differs from the unsharded run's"
    );
    assert!(
        merged == whole,
        "merged JSON differs from the unsharded run's"
    );
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&whole).unwrap();
    assert_eq!(rows.len(), 12);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_missing_duplicated_or_foreign_shard_is_refused() {
    let dir = workdir("refuse");
    let (_, files) = whole_and_shards(&dir);
    let name = |p: &PathBuf| p.display().to_string();
    // Missing: shard 2 left out.
    let out = tiedarch(&dir, &["merge", &name(&files[0]), &name(&files[2])], &[]);
    refused(&out, "shard 2/3 is missing");
    // Duplicated: shard 1 twice, under another name.
    let copy = dir.join("copy-of-shard-1.json");
    std::fs::copy(&files[0], &copy).unwrap();
    let out = tiedarch(&dir, &["merge", "shards", &name(&copy)], &[]);
    refused(&out, "shard 1/3 is given 2 times");
    // Foreign: shard 2 of another case list (other speeds).
    std::fs::write(
        dir.join("other.toml"),
        STUDY.replace("[40, 60]", "[45, 60]"),
    )
    .unwrap();
    let args = [
        "sweep",
        "--study",
        "other.toml",
        "--shard",
        "2/3",
        "--shard-dir",
        "other",
    ];
    ok(tiedarch(&dir, &args, &[]));
    let other = std::fs::read_dir(dir.join("other"))
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let out = tiedarch(
        &dir,
        &["merge", &name(&files[0]), &name(&other), &name(&files[2])],
        &[],
    );
    refused(&out, "another run");
    // Foreign: another program version.
    let text = std::fs::read_to_string(&files[1]).unwrap();
    let old = dir.join("old-version.json");
    std::fs::write(&old, text.replacen(shard_program(), "tiedarch 0.0.1", 1)).unwrap();
    let out = tiedarch(
        &dir,
        &["merge", &name(&files[0]), &name(&old), &name(&files[2])],
        &[],
    );
    refused(&out, "made by tiedarch 0.0.1");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The program name and version a shard file records.
fn shard_program() -> &'static str {
    concat!("tiedarch ", env!("CARGO_PKG_VERSION"))
}

#[test]
fn the_shard_comes_from_slurm_or_kubernetes() {
    let dir = workdir("env");
    // A Slurm array 1-3: task 3 is shard 3/3 (and shard 3 of this study holds 4 cases).
    let slurm = [
        ("SLURM_ARRAY_TASK_ID", "3"),
        ("SLURM_ARRAY_TASK_COUNT", "3"),
        ("SLURM_ARRAY_TASK_MIN", "1"),
    ];
    let out = ok(tiedarch(&dir, &sweep("m.csv", &["--shard", "env"]), &slurm));
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(said.starts_with("shard 3/3: 4 of 12 cases"), "{said}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("SLURM_ARRAY_TASK_ID=3"));
    // An Indexed Job's index without the count this program documents.
    let out = tiedarch(&dir, &sweep("m.csv", &[]), &[("JOB_COMPLETION_INDEX", "0")]);
    refused(&out, "TIEDARCH_SHARDS");
    // `--shard env` with no scheduler around.
    let out = tiedarch(&dir, &sweep("m.csv", &["--shard", "env"]), &[]);
    refused(&out, "--shard");
    let _ = std::fs::remove_dir_all(&dir);
}
