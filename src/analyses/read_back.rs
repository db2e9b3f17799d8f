//! Deserialisers for result rows read back from files (shard files of `--shard`): the
//! fields that are written from `&'static str` names or from numbers that may be NaN.

use serde::{Deserialize, Deserializer};

/// A name written from a `&'static str` field. Spelled as an alias, serde's derive does
/// not take the field for one borrowed from the input (which would tie the row to it), and
/// [`interned`] reads it back.
pub type Name = &'static str;

/// Deserialises a name written from a `&'static str` field back into one: the few distinct
/// names (models, methods) are interned once each.
pub fn interned<'de, D: Deserializer<'de>>(d: D) -> Result<&'static str, D::Error> {
    use std::collections::BTreeSet;
    use std::sync::{Mutex, OnceLock};
    static NAMES: OnceLock<Mutex<BTreeSet<&'static str>>> = OnceLock::new();
    let name = String::deserialize(d)?;
    let mut names = NAMES
        .get_or_init(|| Mutex::new(BTreeSet::new()))
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Some(&known) = names.get(name.as_str()) {
        return Ok(known);
    }
    let leaked: &'static str = Box::leak(name.into_boxed_str());
    names.insert(leaked);
    Ok(leaked)
}

/// Deserialises a number that serde_json wrote as `null` because it was not finite, as NaN.
pub fn number_or_nan<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}
