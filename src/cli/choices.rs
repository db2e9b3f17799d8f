//! The parsers of the flags' values: a choice of a `clap::ValueEnum` (trimmed, any case),
//! its bad value reported as an [`InputError`], and the number ranges and lists.

use clap::ValueEnum;
use clap::builder::{EnumValueParser, PossibleValue, TypedValueParser};
use clap::error::{ContextKind, ContextValue, ErrorKind};
use std::ffi::OsStr;
use std::marker::PhantomData;
use tiedarch::analyses::sweep;
use tiedarch::error::InputError;

/// A choice of `E` given to a flag, surrounding blanks ignored (`--models "mfm, sa"`); the
/// flag's `ignore_case` makes it case-blind.
#[derive(Clone)]
pub struct Choice<E>(PhantomData<E>);

/// The parser of a choice of `E` (`#[arg(value_parser = choice::<E>())]`).
pub fn choice<E>() -> Choice<E> {
    Choice(PhantomData)
}

impl<E: ValueEnum + Clone + Send + Sync + 'static> TypedValueParser for Choice<E> {
    type Value = E;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<E, clap::Error> {
        let trimmed = value.to_str().map_or(value, |v| OsStr::new(v.trim()));
        EnumValueParser::<E>::new().parse_ref(cmd, arg, trimmed)
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(
            E::value_variants()
                .iter()
                .filter_map(ValueEnum::to_possible_value),
        ))
    }
}

/// `text` as a choice of `E` for `flag` (a study file's values), refused as clap refuses
/// a flag's.
pub fn parse_choice<E: ValueEnum>(flag: &str, text: &str) -> Result<E, InputError> {
    E::from_str(text.trim(), true).map_err(|_| {
        let names: Vec<String> = E::value_variants()
            .iter()
            .filter_map(|v| v.to_possible_value().map(|p| p.get_name().to_string()))
            .collect();
        invalid(flag, text.trim(), &names)
    })
}

/// The house form of a bad choice: the flag, the value and the allowed names.
fn invalid(flag: &str, value: &str, names: &[String]) -> InputError {
    InputError::invalid(
        flag,
        format!("`{value}`"),
        format!("one of {}", names.join(", ")),
    )
}

/// A clap error for a value outside a flag's choices, as an [`InputError`] naming the
/// flag (`--models`), the value and the choices; `None` for any other error.
pub fn invalid_choice(e: &clap::Error) -> Option<InputError> {
    if e.kind() != ErrorKind::InvalidValue {
        return None;
    }
    let string = |kind| match e.get(kind) {
        Some(ContextValue::String(s)) => Some(s.clone()),
        _ => None,
    };
    let names = match e.get(ContextKind::ValidValue) {
        Some(ContextValue::Strings(names)) if !names.is_empty() => names.clone(),
        _ => return None,
    };
    let arg = string(ContextKind::InvalidArg)?;
    let flag = arg.split_whitespace().next().unwrap_or(&arg);
    let value = string(ContextKind::InvalidValue)?;
    Some(invalid(flag, &value, &names))
}

/// The most values one `A:B:STEP` range gives.
const MAX_RANGE_VALUES: usize = 10_000;

/// `A:B:STEP` (inclusive of B within a tenth of a step) or a comma list.
pub fn parse_range(flag: &str, text: &str) -> Result<Vec<f64>, InputError> {
    let bad = || {
        InputError::invalid(
            flag,
            format!("`{text}`"),
            "A:B:STEP with STEP > 0 and A ≤ B, or a comma list of numbers",
        )
    };
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() == 3 {
        let v: Vec<f64> = parts
            .iter()
            .map(|p| p.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| bad())?;
        let (a, b, step) = (v[0], v[1], v[2]);
        if !(step > 0.0 && a <= b && (b - a).is_finite()) {
            return Err(bad());
        }
        // Counted as `grid` counts, before it is built (at most f64::MAX where a tiny
        // step overflows).
        let count = (((b - a) / step + 0.1).floor() + 1.0).min(f64::MAX);
        if count > MAX_RANGE_VALUES as f64 {
            return Err(InputError::invalid(
                flag,
                format!("`{text}`"),
                format!(
                    "a range of at most {MAX_RANGE_VALUES} values (this one has {count:.4e}); a longer step or a shorter range"
                ),
            ));
        }
        return Ok(sweep::grid(a, b, step));
    }
    parse_list(flag, text)
}

/// A comma list of numbers.
pub fn parse_list(flag: &str, text: &str) -> Result<Vec<f64>, InputError> {
    text.split(',')
        .map(|p| {
            p.trim().parse::<f64>().map_err(|_| {
                InputError::invalid(flag, format!("`{text}`"), "a comma list of numbers")
            })
        })
        .collect()
}
