//! Bad input: each case gives one clear line naming the key, the value and what is
//! allowed, exit code 2, and never a panic or a backtrace.

use std::process::Command;

fn tiedarch(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tiedarch"))
        .args(args)
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn temp_scenario(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("tiedarch-bad-input-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

/// Exit code 2 and a single `error:` line on stderr containing every expected fragment.
fn rejects(args: &[&str], fragments: &[&str]) {
    let (code, stdout, stderr) = tiedarch(args);
    assert_eq!(code, 2, "args {args:?}: stderr {stderr}");
    assert!(stdout.is_empty(), "nothing on stdout: {stdout}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "one line: {stderr}");
    assert!(lines[0].starts_with("error: "), "{stderr}");
    assert!(
        !stderr.contains("panicked") && !stderr.contains("backtrace"),
        "{stderr}"
    );
    for f in fragments {
        assert!(lines[0].contains(f), "`{f}` missing from: {}", lines[0]);
    }
}

#[test]
fn malformed_toml() {
    let path = temp_scenario("malformed.toml", "[bridge\nspan = 300\n");
    rejects(
        &["modal", "--scenario", &path],
        &["not valid TOML", "malformed.toml", "line"],
    );
}

#[test]
fn unknown_key() {
    let path = temp_scenario("unknown.toml", "[bridge]\nspam = 3\n");
    rejects(
        &["modal", "--scenario", &path],
        &["bridge.spam", "3", "bridge.span"],
    );
    rejects(
        &["static", "--set", "bridge.spam=3"],
        &["bridge.spam", "bridge.span"],
    );
}

#[test]
fn negative_span() {
    rejects(
        &["modal", "--set", "bridge.span=-300"],
        &["bridge.span", "-300", "50 to 600 m"],
    );
    let path = temp_scenario("negative.toml", "[bridge]\nspan = -300.0\n");
    rejects(
        &["static", "--scenario", &path],
        &["bridge.span", "-300", "50 to 600 m"],
    );
}

#[test]
fn zero_hangers() {
    rejects(
        &["modal", "--set", "bridge.hangers=0"],
        &["bridge.hangers", "0", "whole number from 3"],
    );
}

#[test]
fn zero_stiffness_ratio() {
    rejects(
        &["modal", "--set", "bridge.eps_f=0"],
        &["bridge.eps_f", "0", "0.01 to 1"],
    );
}

#[test]
fn non_numeric_set() {
    rejects(
        &["modal", "--set", "bridge.span=abc"],
        &["bridge.span", "abc", "a number"],
    );
    rejects(&["modal", "--set", "bridge.span"], &["--set", "key=value"]);
}

#[test]
fn missing_scenario_file() {
    rejects(
        &["modal", "--scenario", "/no/such/file.toml"],
        &["/no/such/file.toml", "not found", "paper-300"],
    );
}

#[test]
fn cross_field_checks() {
    // B = B/L · L must be at least 5 m, and |e| at most B/2.
    rejects(
        &["modal", "--set", "bridge.width_ratio=0.01"],
        &["bridge.width_ratio", "5 m"],
    );
    rejects(
        &["modal", "--set", "load.eccentricity=11"],
        &["load.eccentricity", "11", "B/2"],
    );
}

#[test]
fn good_input_gives_json() {
    let (code, stdout, stderr) =
        tiedarch(&["modal", "--scenario", "beam", "--modes", "3", "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["scenario"], "beam");
    assert_eq!(v["modes"].as_array().unwrap().len(), 3);
    for key in ["index", "frequency_hz", "period_s", "class"] {
        assert!(v["modes"][0].get(key).is_some(), "{key}");
    }
}

#[test]
fn axle_layouts() {
    let good = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/trains/lm71-axles.toml");
    let (code, stdout, stderr) = tiedarch(&[
        "run",
        "--scenario",
        "beam",
        "--model",
        "sa",
        "--alpha",
        "0.3",
        "--axles",
        good,
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["status"], "ok");
    assert!(v["daf"]["girder_u3_0.50"].as_f64().unwrap() > 0.9);
    let bad = temp_scenario("axles.toml", "[[axle]]\nposition = 0.0\nload = -250e3\n");
    rejects(
        &[
            "run",
            "--scenario",
            "beam",
            "--model",
            "sa",
            "--alpha",
            "0.3",
            "--axles",
            &bad,
        ],
        &[
            "axle[0].load",
            "-250000",
            "greater than 0 and at most 100000000 N",
        ],
    );
}

/// Found while pinning an axle found by the train property (tests/parsers.rs): a value out
/// of range was echoed as TOML writes it, `1e300` as 301 digits; messages now show `1e300`.
#[test]
fn issue14_an_error_echoed_1e300_as_301_digits() {
    rejects(
        &["modal", "--set", "bridge.span=1e300"],
        &["`bridge.span`: 1e300 (allowed: a number from 50 to 600 m)"],
    );
}

/// Found by the app's random-click run (tests/ui.rs): a number typed out of range was named
/// as Rust prints the number it parsed to, `-infinity` as `-inf` and `nan` as `NaN` (in
/// the app, a non-finite number on the screen); it is now named as it was typed.
#[test]
fn issue14_a_value_typed_out_of_range_was_named_as_rust_prints_it() {
    for (typed, fragment) in [
        ("-infinity", "`bridge.span`: -infinity (allowed"),
        ("nan", "`bridge.span`: nan (allowed"),
        ("1E300", "`bridge.span`: 1E300 (allowed"),
    ] {
        rejects(
            &["modal", "--set", &format!("bridge.span={typed}")],
            &[fragment],
        );
    }
}

/// Found reading the range parser for the `--set` count check (issue 14): a range of more
/// than 10 000 values was refused as if its step or its ends were wrong ("STEP > 0 and
/// A ≤ B"); it is now refused with its count and the limit.
#[test]
fn issue14_a_range_of_too_many_values_was_refused_as_malformed() {
    rejects(
        &words("sweep --models mfm --theta 0.001:10:1e-9"),
        &["`--theta`", "at most 10000 values", "this one has 9.9990e9"],
    );
    rejects(
        &words("envelope --trains hslm-a --kmh 1:400:1e-320"),
        &["`--kmh`", "at most 10000 values", "this one has 1.7977e308"],
    );
}

/// A command line's words.
fn words(line: &str) -> Vec<&str> {
    line.split_whitespace().collect()
}

/// Issue 14: `run --set run.dt=1e-6` ran for hours (8.1 million steps on paper-300); a
/// passage of more than `run.max_steps` steps is now refused before it starts, naming the
/// key, the count and the limit.
#[test]
fn issue14_a_passage_of_millions_of_steps_ran_for_hours() {
    let limit = "run.max_steps = 50000";
    rejects(
        &words("run --model nsa --theta 0.38 --set run.dt=1e-6"),
        &["`run.dt`", "1e-6 s", limit, "8.1172e6 steps"],
    );
    // Without run.dt the speed sets the count: ϑ = 1e-4 takes days at the spec's step.
    rejects(
        &words("run --model mfm --theta 1e-4"),
        &["`speed`", limit, "steps"],
    );
    rejects(
        &words("run --model mfm --theta 0.38 --set run.max_steps=100"),
        &["`speed`", "run.max_steps = 100", "2.0700e2 steps"],
    );
}

/// Issue 14: a product of `--set` lists (or a long speed range over several models) was
/// built in full and run for hours; a sweep of more cases or bridge variants than one
/// process should take is refused with its count before any case is built.
#[test]
fn issue14_a_sweep_of_a_huge_case_list_ran_for_hours() {
    let list = |values: Vec<String>| values.join(",");
    let hangers = list((3..=40).map(|m| m.to_string()).collect());
    let eps = list((1..=30).map(|k| format!("{}", k as f64 / 100.0)).collect());
    let (hangers, eps) = (
        format!("bridge.hangers={hangers}"),
        format!("bridge.eps_f={eps}"),
    );
    rejects(
        &["sweep", "--theta", "0.38", "--set", &hangers, "--set", &eps],
        &[
            "1140 bridge variants",
            "3420 cases",
            "at most 1000 variants",
        ],
    );
    let long = "sweep --models mfm,sa,nsa --theta 0.01:10:0.001";
    rejects(
        &words(long),
        &[
            "1 bridge variants × 29973 passages each = 29973 cases",
            "20000 cases",
        ],
    );
    // The same for an envelope: ten trains at 9991 speeds.
    rejects(
        &words("envelope --trains hslm-a --kmh 100:1099:0.1"),
        &["`--trains/--kmh`", "99910 cases", "20000 cases"],
    );
    // One shard of four runs a quarter of them: within the limit, so it is not refused
    // for its count (here only the bad span stops it).
    let (code, _, stderr) = tiedarch(&words(&format!("{long} --set bridge.span=1 --shard 1/4")));
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("bridge.span") && !stderr.contains("cases"),
        "{stderr}"
    );
}

/// Issue 14: an unknown model in `sweep --models` was reported as `--model`.
#[test]
fn issue14_sweep_models_errors_named_the_run_flag() {
    rejects(
        &words("sweep --models mfm,spam --theta 0.38"),
        &["`--models`", "`spam`", "one of mfm, sa, nsa, nsa-c"],
    );
}

/// Issue 14: the key table's largest counts (99 hangers of 128 cable elements) built a
/// model of 87 425 equations (97 025 with 16 rib elements per panel, the default since
/// issue 17) whose dead state alone ran for minutes; a model of more than 50 000 equations
/// is now refused before anything is solved, with its size.
#[test]
fn issue14_the_largest_mesh_counts_ran_for_minutes() {
    rejects(
        &words("modal --set bridge.hangers=99 --set mesh.hanger_elements=128"),
        &[
            "mesh.hanger_elements",
            "97025 equations",
            "at most 50000 equations",
        ],
    );
}

/// Issue 15: a value outside a flag's choices is one line naming the flag, the value and
/// the choices (clap's own report was four lines), and the choices keep their spellings:
/// any case, blanks around list items.
#[test]
fn issue15_choices_are_reported_on_one_line_and_keep_their_spellings() {
    rejects(
        &words("run --theta 0.38 --integration spam"),
        &[
            "`--integration`",
            "`spam`",
            "one of reduced, linearised, nonlinear",
        ],
    );
    rejects(
        &words("envelope --model x --kmh 200"),
        &["`--model`", "`x`", "one of mfm, sa, nsa, nsa-c"],
    );
    let (code, stdout, stderr) = tiedarch(&[
        "sweep",
        "--scenario",
        "beam",
        "--models",
        "MFM, nsa-c",
        "--kmh",
        "100",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let rows: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let models: Vec<&str> = rows
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["model"].as_str().unwrap())
        .collect();
    assert_eq!(models, ["mfm", "nsa-c"]);
}

/// Issue 15: the core's errors name its fields (`theta`, `lp_ratio`); the CLI names the
/// flags the user gave.
#[test]
fn issue15_core_field_errors_name_the_flags() {
    rejects(
        &words("sweep --scenario beam --theta 0.3 --models mfm"),
        &["`--theta`", "0.3", "a tied-arch scenario"],
    );
    rejects(
        &words("run --scenario beam --alpha 0.3 --lp-ratio 20"),
        &["`--lp-ratio`", "20", "at most 10"],
    );
}
