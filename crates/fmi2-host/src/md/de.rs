//! Deserializer helpers for the attribute forms of the FMI 2.0 schema (XSD booleans, index and
//! word lists, defaults).

use serde::Deserialize;
use serde::de::Deserializer;

// ------------------------------------------------------------------------------------------
// Deserializer helpers
// ------------------------------------------------------------------------------------------

/// An XSD boolean: `true`, `false`, `1`, `0` (surrounding whitespace allowed).
pub(super) fn parse_xsd_bool(s: &str) -> Option<bool> {
    match s.trim() {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

pub(super) fn xsd_bool<'de, D: Deserializer<'de>>(d: D) -> Result<bool, D::Error> {
    let s = String::deserialize(d)?;
    parse_xsd_bool(&s).ok_or_else(|| {
        serde::de::Error::custom(format!(
            "invalid boolean \"{s}\" (expected true, false, 1 or 0)"
        ))
    })
}

pub(super) fn opt_xsd_bool<'de, D: Deserializer<'de>>(d: D) -> Result<Option<bool>, D::Error> {
    xsd_bool(d).map(Some)
}

/// A space-separated list of 1-based indices (`dependencies=""` is the empty list).
pub(super) fn opt_index_list<'de, D: Deserializer<'de>>(
    d: D,
) -> Result<Option<Vec<u32>>, D::Error> {
    let s = String::deserialize(d)?;
    s.split_whitespace()
        .map(|t| {
            t.parse::<u32>().map_err(|_| {
                serde::de::Error::custom(format!("invalid index \"{t}\" in dependencies"))
            })
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
}

/// A space-separated list of words.
pub(super) fn opt_word_list<'de, D: Deserializer<'de>>(
    d: D,
) -> Result<Option<Vec<String>>, D::Error> {
    let s = String::deserialize(d)?;
    Ok(Some(s.split_whitespace().map(str::to_string).collect()))
}

pub(super) fn default_one() -> f64 {
    1.0
}

// ------------------------------------------------------------------------------------------
// The document
// ------------------------------------------------------------------------------------------
