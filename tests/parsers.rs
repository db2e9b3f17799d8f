//! Property tests of every input parser (issue 14, item 1): scenario TOML and `--set`, train
//! TOML (`[[axle]]`), the CLI's ranges and lists, and the paper cache's entries.
//!
//! Most generated inputs are structurally valid, with numbers at and beyond every key's
//! range (0, −0, negatives, 1e-300, 1e300, the smallest subnormal, f64::MAX, NaN, ±inf, the
//! bounds and their neighbours, counts far beyond any limit) and values of the wrong type;
//! some are then broken by a truncation, a deleted or an inserted character. The property
//! everywhere: the result is `Ok`, or an input error that names the key (or, for text that
//! is not TOML at all, the file); never a panic, never a hang.
//!
//! Cases per property: `PROPTEST_CASES` (default 256; the CLI property, which starts the
//! binary per case, runs a tenth of them). A long run:
//! `PROPTEST_CASES=25000 cargo test --no-default-features --test parsers` (about 4 minutes
//! on 2 cores, most of it the 500-fold train files and the 2 500 runs of the binary).

use proptest::prelude::*;
use proptest::sample::select;
use std::collections::BTreeMap;
use std::time::{Duration, Instant};
use tiedarch::error::{CompressedHanger, InputError, Instability};
use tiedarch::loads::axle_train::AxleTrain;
use tiedarch::loads::trains::Train;
use tiedarch::paper::{self, Failure, Outcome, Trace};
use tiedarch::scenario::Scenario;
use tiedarch::scenario::keys::{KEYS, KeyKind, KeySpec};

/// The cases of one property: `PROPTEST_CASES` (default 256) divided by `divisor`.
fn config(divisor: u32) -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse::<u32>().ok())
        .unwrap_or(256);
    ProptestConfig {
        cases: (cases / divisor).max(8),
        // A failure shrinks for at most 2048 steps (a 500-fold train file shrinks slowly).
        max_shrink_iters: 2048,
        ..ProptestConfig::default()
    }
}

/// A float as TOML writes it (`nan`, `inf`, `-inf` for the non-finite ones).
fn toml_float(x: f64) -> String {
    if x.is_nan() {
        "nan".to_string()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_string()
    } else {
        format!("{x:?}")
    }
}

/// A TOML string literal of `text`.
fn quoted(text: &str) -> String {
    toml::Value::String(text.to_string()).to_string()
}

/// The numbers every key is tried with, whatever its range.
const EXTREMES: [f64; 16] = [
    0.0,
    -0.0,
    -1.0,
    1.0,
    1e-300,
    -1e-300,
    1e300,
    -1e300,
    5e-324,
    f64::MIN_POSITIVE,
    f64::MAX,
    f64::MIN,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e9,
];

/// Values of the wrong type for any key, as valid TOML, and now and then a literal TOML
/// refuses (an integer beyond i64, a bare dot, nothing).
fn odd_literal() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => select(vec![
            "\"300\"",
            "true",
            "[1.0, 2.0]",
            "[]",
            "{ x = 1 }",
            "1979-05-27T07:32:00Z",
            "'literal'",
            "0x7f",
            "1_000",
            "+nan",
            "-nan",
            "+inf",
            "15.5",
            "1e2",
        ]),
        1 => select(vec!["9223372036854775808", "-9223372036854775809", "1e400", "0.", ""]),
    ]
    .prop_map(String::from)
}

/// A value text for `spec`: its bounds and their neighbours, extremes, values in its
/// range, arbitrary numbers and values of the wrong type.
fn value_for(spec: &'static KeySpec) -> BoxedStrategy<String> {
    match spec.kind {
        KeyKind::Float { min, max, .. } => {
            let mut edges = EXTREMES.to_vec();
            edges.extend([
                min,
                max,
                min.next_up(),
                min.next_down(),
                max.next_up(),
                max.next_down(),
            ]);
            prop_oneof![
                4 => select(edges).prop_map(toml_float),
                3 => (min..=max).prop_map(toml_float),
                1 => any::<f64>().prop_map(toml_float),
                1 => any::<i64>().prop_map(|i| i.to_string()),
                1 => odd_literal(),
            ]
            .boxed()
        }
        KeyKind::Int { min, max } => prop_oneof![
            4 => select(vec![min, max, min - 1, max + 1, 0, -1, i64::MAX, i64::MIN, 1 << 40])
                .prop_map(|i| i.to_string()),
            3 => (min..=max).prop_map(|i| i.to_string()),
            1 => any::<i64>().prop_map(|i| i.to_string()),
            1 => select(EXTREMES.to_vec()).prop_map(toml_float),
            1 => odd_literal(),
        ]
        .boxed(),
        KeyKind::Choice(words) => prop_oneof![
            3 => select(words).prop_map(quoted),
            1 => any::<String>().prop_map(|s| quoted(&s)),
            1 => odd_literal(),
        ]
        .boxed(),
        KeyKind::Text => prop_oneof![
            3 => any::<String>().prop_map(|s| quoted(&s)),
            1 => odd_literal(),
        ]
        .boxed(),
    }
}

/// Keys no scenario has, at the root, in a table, below a key and with a wrong case.
const UNKNOWN_KEYS: [&str; 6] = [
    "spam",
    "bridge.spam",
    "bridge.span.x",
    "Bridge.span",
    "mesh.girder_per_panel.deep",
    "overrides",
];

/// `(key, value)` pairs: distinct documented keys with generated values, now and then a
/// key given twice and an unknown key.
fn assignments() -> impl Strategy<Value = Vec<(String, String)>> {
    let indices: Vec<usize> = (0..KEYS.len()).collect();
    let known = prop::sample::subsequence(indices, 0..16).prop_flat_map(|keys| {
        keys.into_iter()
            .map(|i| (Just(KEYS[i].key.to_string()), value_for(&KEYS[i])))
            .collect::<Vec<_>>()
    });
    let unknown =
        (select(UNKNOWN_KEYS.to_vec()), value_for(&KEYS[2])).prop_map(|(k, v)| (k.to_string(), v));
    (
        known,
        prop_oneof![8 => Just(None), 1 => unknown.prop_map(Some)],
        prop_oneof![15 => Just(false), 1 => Just(true)],
    )
        .prop_map(|(mut pairs, unknown, twice)| {
            if let (true, Some(first)) = (twice, pairs.first().cloned()) {
                pairs.push(first);
            }
            pairs.extend(unknown);
            pairs
        })
}

/// A scenario file of `pairs`: root keys, then one `[table]` per table, or every key dotted
/// at the root.
fn render(pairs: &[(String, String)], dotted: bool) -> String {
    let mut tables: BTreeMap<&str, Vec<String>> = BTreeMap::new();
    for (key, value) in pairs {
        let (table, name) = match key.rsplit_once('.') {
            Some((t, n)) if !dotted => (t, n),
            _ => ("", key.as_str()),
        };
        tables
            .entry(table)
            .or_default()
            .push(format!("{name} = {value}"));
    }
    let mut text = String::new();
    for (table, lines) in &tables {
        if !table.is_empty() {
            text.push_str(&format!("\n[{table}]\n"));
        }
        for line in lines {
            text.push_str(line);
            text.push('\n');
        }
    }
    text
}

/// A syntax-breaking edit: none, a truncation, a deleted or an inserted character.
#[derive(Debug, Clone)]
enum Edit {
    None,
    Truncate(usize),
    Delete(usize),
    Insert(usize, char),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        15 => Just(Edit::None),
        1 => any::<usize>().prop_map(Edit::Truncate),
        1 => any::<usize>().prop_map(Edit::Delete),
        1 => (any::<usize>(), select(vec!['[', ']', '=', '"', '\'', '\n', '.', '#', '{', '}', ',', '\\', 'é']))
            .prop_map(|(at, c)| Edit::Insert(at, c)),
    ]
}

/// `text` with `edit` applied at a character boundary.
fn apply(text: &str, edit: &Edit) -> String {
    let boundary = |at: usize| {
        let mut i = at % (text.len() + 1);
        while !text.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    let mut out = text.to_string();
    match *edit {
        Edit::None => {}
        Edit::Truncate(at) => out.truncate(boundary(at)),
        Edit::Delete(at) => {
            let i = boundary(at);
            if i < out.len() {
                out.remove(i);
            }
        }
        Edit::Insert(at, c) => out.insert(boundary(at), c),
    }
    out
}

/// Whether `key` is a documented scenario key.
fn documented(key: &str) -> bool {
    KEYS.iter().any(|k| k.key == key)
}

/// The scenario property: `Ok` only for TOML text, and then the scenario survives a round
/// trip through its own TOML; a syntax error only for text that is not TOML; every other
/// error names a documented key (a bad value) or the unknown key itself.
fn check_scenario(text: &str, sets: &[String]) -> Result<(), TestCaseError> {
    let is_toml = text.parse::<toml::Table>().is_ok();
    match Scenario::from_toml("fuzz.toml", text, sets) {
        Ok(s) => {
            prop_assert!(is_toml);
            let again = toml::to_string(&s).map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert_eq!(Scenario::from_toml("again", &again, &[]), Ok(s));
        }
        Err(InputError::Syntax {
            source_name,
            message,
        }) => {
            prop_assert!(!is_toml, "TOML text reported as a syntax error: {message}");
            prop_assert_eq!(source_name, "fuzz.toml");
            prop_assert!(!message.is_empty() && !message.contains('\n'));
        }
        Err(InputError::InvalidValue { key, allowed, .. }) => {
            prop_assert!(documented(&key), "InvalidValue of `{key}`");
            prop_assert!(!allowed.is_empty());
        }
        Err(InputError::UnknownKey { key, allowed, .. }) => {
            prop_assert!(!documented(&key), "documented key `{key}` called unknown");
            prop_assert!(!allowed.is_empty());
        }
        Err(InputError::SetSyntax { arg }) => {
            prop_assert!(sets.contains(&arg) && !arg.contains('='));
        }
        Err(e) => prop_assert!(false, "unexpected error: {e}"),
    }
    Ok(())
}

/// A `--set` argument: a documented key (sometimes padded) with a value text (sometimes
/// without TOML's quotes, as a shell passes it), an unknown key, or no `=` at all.
fn set_arg() -> impl Strategy<Value = String> {
    let known = (0..KEYS.len()).prop_flat_map(|i| {
        let key = KEYS[i].key;
        (select(vec!["", " "]), value_for(&KEYS[i]), any::<bool>()).prop_map(
            move |(pad, value, unquoted)| {
                let value = if unquoted {
                    value.trim_matches('"')
                } else {
                    &value
                };
                format!("{pad}{key}{pad}={value}")
            },
        )
    });
    prop_oneof![
        6 => known,
        1 => (select(UNKNOWN_KEYS.to_vec()), any::<String>()).prop_map(|(k, v)| format!("{k}={v}")),
        1 => any::<String>(),
    ]
}

/// The keys whose checks relate several keys: setting one key may be refused in their name
/// (the deck width, the eccentricity, and the weights of eq. 10: the arch's, named by the
/// span, and the tie's, named by the non-structural load).
const CROSS_FIELD_KEYS: [&str; 4] = [
    "bridge.width_ratio",
    "load.eccentricity",
    "bridge.span",
    "bridge.nonstructural_ratio",
];

proptest! {
    #![proptest_config(config(1))]

    /// Scenario files with every key at and beyond its range, some broken.
    #[test]
    fn scenario_files_give_a_scenario_or_an_error_naming_the_key(
        pairs in assignments(),
        dotted in any::<bool>(),
        edit in edit(),
    ) {
        check_scenario(&apply(&render(&pairs, dotted), &edit), &[])?;
    }

    /// One documented key set outside its range in an otherwise valid file is refused,
    /// and the error names that key.
    #[test]
    fn a_value_outside_its_range_is_refused_naming_its_key(
        (key, value) in (0..KEYS.len()).prop_flat_map(|i| (Just(KEYS[i].key), outside(&KEYS[i]))),
        dotted in any::<bool>(),
    ) {
        let text = render(&[(key.to_string(), value.clone())], dotted);
        match Scenario::from_toml("fuzz.toml", &text, &[]) {
            Err(InputError::InvalidValue { key: named, .. }) => prop_assert_eq!(named, key),
            // An integer literal beyond i64 is not TOML at all.
            Err(InputError::Syntax { .. }) => prop_assert!(text.parse::<toml::Table>().is_err()),
            other => prop_assert!(false, "{key} = {value}: {other:?}"),
        }
    }

    /// `--set` overrides on the paper-300 file and on an empty one.
    #[test]
    fn set_arguments_give_a_scenario_or_an_error_naming_the_key(
        sets in prop::collection::vec(set_arg(), 0..6),
        on_paper in any::<bool>(),
    ) {
        let text = if on_paper { tiedarch::scenario::BUILTINS[0].1 } else { "" };
        check_scenario(text, &sets)?;
        // Each argument alone: its own error names its key as typed.
        for set in &sets {
            let result = Scenario::from_toml("fuzz.toml", text, std::slice::from_ref(set));
            let Some((key, _)) = set.split_once('=') else {
                prop_assert_eq!(result, Err(InputError::SetSyntax { arg: set.clone() }));
                continue;
            };
            let key = key.trim();
            match result {
                Ok(_) => prop_assert!(documented(key)),
                Err(InputError::UnknownKey { key: named, .. }) => {
                    prop_assert!(named == key && !documented(key), "{set}: unknown `{named}`");
                }
                Err(InputError::InvalidValue { key: named, .. }) => {
                    prop_assert!(named == key || CROSS_FIELD_KEYS.contains(&named.as_str()), "{set}: `{named}`");
                }
                Err(e) => prop_assert!(false, "{set}: {e}"),
            }
        }
    }

    /// `[[axle]]` files: extreme positions, loads and masses, missing, unknown and
    /// mistyped fields, many axles, some broken.
    #[test]
    fn train_files_give_axles_or_an_error_naming_the_axle_field(
        axles in prop::collection::vec(axle_table(), 0..40),
        many in prop_oneof![9 => Just(1usize), 1 => Just(500usize)],
        edit in edit(),
    ) {
        let mut text = String::new();
        for _ in 0..many {
            for a in &axles {
                text.push_str(a);
            }
        }
        let text = apply(&text, &edit);
        let parsed = AxleTrain::parse_layout("fuzz.toml", &text);
        match &parsed {
            Ok(axles) => {
                prop_assert!(!axles.is_empty());
                // Within the documented ranges (AXLE_FIELDS): 0 to 10 km, (0, 1e8] N, 0 to 1e7 kg.
                for a in axles {
                    prop_assert!((0.0..=10_000.0).contains(&a.position), "{a:?}");
                    prop_assert!(a.load > 0.0 && a.load <= 1e8, "{a:?}");
                    prop_assert!(a.mass.is_none_or(|m| (0.0..=1e7).contains(&m)), "{a:?}");
                }
            }
            Err(InputError::InvalidValue { key, .. }) => {
                let field = key == "axle"
                    || key.strip_prefix("axle[").and_then(|r| r.split_once("].")).is_some_and(
                        |(i, f)| i.parse::<usize>().is_ok() && ["position", "load", "mass"].contains(&f),
                    );
                prop_assert!(field, "InvalidValue of `{key}`");
            }
            Err(InputError::Syntax { source_name, message }) => {
                prop_assert_eq!(source_name, "fuzz.toml");
                prop_assert!(!message.is_empty() && !message.contains('\n'));
            }
            Err(e) => prop_assert!(false, "unexpected error: {e}"),
        }
        // A user train is the same parse under a name.
        let train = Train::from_toml("fuzz", "fuzz.toml", &text);
        prop_assert_eq!(train.map(|t| t.axles), parsed);
    }

    /// Cache entries: whole, truncated, edited, holding another key, or anything at all.
    #[test]
    fn cache_entries_are_used_only_when_whole_and_of_their_key(
        entry in cache_entry(),
        edit in edit(),
        other_key in prop_oneof![Just(None), any::<String>().prop_map(Some)],
        noise in prop_oneof![9 => Just(None), 1 => any::<String>().prop_map(Some)],
    ) {
        let key = entry.key.clone();
        let whole = serde_json::to_string(&entry).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let text = noise.unwrap_or_else(|| apply(&whole, &edit));
        let asked = other_key.unwrap_or_else(|| key.clone());
        match paper::parse_cache_entry(&text, &asked) {
            Ok(o) => {
                prop_assert_eq!(&o.key, &asked);
                // A strict prefix of an entry is never taken for one.
                prop_assert!(!(whole.starts_with(&text) && text.len() < whole.len()));
                if text == whole {
                    prop_assert_eq!(serde_json::to_string(&o).ok(), Some(whole));
                }
            }
            Err(why) => {
                prop_assert!(!why.is_empty());
                prop_assert!(text != whole || asked != key, "a whole entry of its key refused: {why}");
            }
        }
    }
}

/// A value outside `spec`'s range or of the wrong type.
fn outside(spec: &'static KeySpec) -> BoxedStrategy<String> {
    match spec.kind {
        KeyKind::Float { min, max, min_open } => {
            let low = if min_open { min } else { min.next_down() };
            select(vec![
                toml_float(low),
                toml_float(max.next_up()),
                toml_float(max * 2.0 + 1.0),
                toml_float(min - 1e300),
                "nan".into(),
                "inf".into(),
                "-inf".into(),
                "1e400".into(),
                "\"1\"".into(),
                "true".into(),
                "[]".into(),
            ])
            .boxed()
        }
        KeyKind::Int { min, max } => select(vec![
            (min - 1).to_string(),
            (max + 1).to_string(),
            i64::MIN.to_string(),
            i64::MAX.to_string(),
            "9223372036854775808".into(),
            "1.5".into(),
            "nan".into(),
            "\"3\"".into(),
        ])
        .boxed(),
        KeyKind::Choice(_) => {
            select(vec!["\"suspension\"".to_string(), "1".into(), "[]".into()]).boxed()
        }
        KeyKind::Text => select(vec!["1".to_string(), "true".into(), "{ a = 1 }".into()]).boxed(),
    }
}

/// One `[[axle]]` table: each field present with an extreme, in-range, arbitrary or
/// mistyped value, or absent; sometimes an unknown field.
fn axle_table() -> impl Strategy<Value = String> {
    let number = || {
        prop_oneof![
            4 => select(EXTREMES.to_vec()).prop_map(toml_float),
            2 => select(vec![1e4, 1e4f64.next_up(), 1e7, 1e7f64.next_up(), 1e8, 1e8f64.next_up()])
                .prop_map(toml_float),
            3 => (0.0..500.0f64).prop_map(toml_float),
            1 => any::<f64>().prop_map(toml_float),
            1 => any::<i64>().prop_map(|i| i.to_string()),
            1 => odd_literal(),
        ]
    };
    let field = |name: &'static str| {
        prop_oneof![
            6 => number().prop_map(move |v| format!("{name} = {v}\n")),
            1 => Just(String::new()),
        ]
    };
    (
        field("position"),
        field("load"),
        field("mass"),
        prop_oneof![9 => Just(String::new()), 1 => Just("speed = 3.0\n".to_string())],
    )
        .prop_map(|(p, l, m, extra)| format!("[[axle]]\n{p}{l}{m}{extra}"))
}

/// A cache entry with arbitrary numbers, texts and histories.
fn cache_entry() -> impl Strategy<Value = Outcome> {
    let numbers = || prop::collection::vec(-1e6..1e6f64, 0..20);
    (
        any::<String>(),
        prop::collection::vec(any::<String>(), 0..3),
        (-1e3..1e3f64, 0.0..10.0f64, any::<bool>(), any::<usize>()),
        prop_oneof![Just(None), any::<String>().prop_map(Some)],
        prop_oneof![
            Just(None),
            (numbers(), numbers(), numbers(), numbers()).prop_map(
                |(t, u075, a075, u075_static)| {
                    Some(Trace {
                        t,
                        u075,
                        a075,
                        u075_static,
                    })
                }
            )
        ],
    )
        .prop_map(
            |(key, sets, (theta, lp_ratio, diverged, steps), message, trace)| Outcome {
                key,
                sets,
                model: "mfm".into(),
                theta,
                alpha: theta * 0.5,
                speed_mps: theta * 100.0,
                lp_ratio,
                solver: "reduced".into(),
                f1_hz: 0.325,
                diverged,
                unstable: !diverged && steps == 0,
                stability_limit_theta: (steps == 0).then_some(0.546),
                failed: message.as_ref().map(|_| {
                    if steps % 2 == 0 {
                        Failure::Other
                    } else {
                        Failure::Unstable(Instability::CompressedHangers {
                            count: steps,
                            hangers: vec![CompressedHanger {
                                number: steps,
                                x1_m: theta,
                                force_n: -lp_ratio * 1e3,
                                both_planes: diverged,
                            }],
                        })
                    }
                }),
                diverged_at_s: diverged.then_some(theta.abs()),
                message,
                steps,
                dt_s: 0.01,
                wall_s: 0.5,
                daf: Default::default(),
                peaks: Vec::new(),
                distributions: None,
                trace,
            },
        )
}

/// A range or list as a user may type it: `A:B:STEP` of extreme, ordinary and malformed
/// numbers, too few or too many colons, comma lists, or anything.
fn range_text() -> impl Strategy<Value = String> {
    let number = || {
        prop_oneof![
            4 => select(EXTREMES.to_vec()).prop_map(|x| format!("{x}")),
            3 => (-10.0..10.0f64).prop_map(|x| format!("{x}")),
            1 => select(vec!["", " 1 ", "1e400", "0x1", "NaN", "infinity", "1e-320", "abc", "1,2"]).prop_map(String::from),
        ]
    };
    prop_oneof![
        4 => (number(), number(), number()).prop_map(|(a, b, s)| format!("{a}:{b}:{s}")),
        2 => (0.0..2.0f64, 0.0..2.0f64, select(vec![1e-4, 1e-3, 0.01, 0.1, 1.0])).prop_map(|(a, b, s)| format!("{a}:{b}:{s}")),
        1 => prop::collection::vec(number(), 1..6).prop_map(|v| v.join(":")),
        2 => prop::collection::vec(number(), 1..6).prop_map(|v| v.join(",")),
        1 => any::<String>(),
    ]
    .prop_filter("a command line has no NUL", |t| !t.contains('\0'))
}

/// Runs the binary with a bad scenario override, so that every accepted range and list
/// ends at that override: exit 2 and one error line naming either the flag or the override.
fn cli_rejects_naming(args: &[String]) -> Result<(), TestCaseError> {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_tiedarch"))
        .args(args)
        .args(["--set", "bridge.span=not-a-number"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| TestCaseError::fail(format!("start: {e}")))?;
    let start = Instant::now();
    while child.try_wait().ok().flatten().is_none() {
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            return Err(TestCaseError::fail(format!(
                "{args:?}: no answer in 60 s (a hang)"
            )));
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let out = child
        .wait_with_output()
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let stderr = String::from_utf8_lossy(&out.stderr);
    prop_assert_eq!(out.status.code(), Some(2), "{:?}: {}", args, stderr);
    prop_assert!(
        stderr.starts_with("error: ") && !stderr.contains("panicked"),
        "{}",
        stderr
    );
    let flag = args[1].split('=').next().unwrap_or_default().to_string();
    let first = stderr.lines().next().unwrap_or_default();
    prop_assert!(
        first.contains(&flag) || first.contains("bridge.span"),
        "{:?}: neither {} nor the override named: {}",
        args,
        flag,
        first
    );
    Ok(())
}

proptest! {
    #![proptest_config(config(10))]

    /// `sweep --theta/--speed/--kmh A:B:STEP|list` and `--lp-ratio list`.
    #[test]
    fn cli_ranges_and_lists_are_parsed_or_refused_naming_the_flag(
        flag in select(vec!["--theta", "--speed", "--kmh", "--lp-ratio"]),
        text in range_text(),
    ) {
        let mut args = vec!["sweep".to_string(), format!("{flag}={text}")];
        if flag == "--lp-ratio" {
            args.push("--theta=0.38".to_string());
        }
        cli_rejects_naming(&args)?;
    }
}

/// Nesting far deeper than any file needs is refused, not followed down the stack.
#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    let depth = 100_000;
    let array = format!("name = {}{}\n", "[".repeat(depth), "]".repeat(depth));
    let inline = format!("name = {}1{}\n", "{ a = ".repeat(depth), " }".repeat(depth));
    for text in [&array, &inline] {
        assert!(Scenario::from_toml("deep.toml", text, &[]).is_err());
        assert!(AxleTrain::parse_layout("deep.toml", text).is_err());
    }
    let json = format!("{}{}", "[".repeat(depth), "]".repeat(depth));
    assert!(paper::parse_cache_entry(&json, "k").is_err());
}
