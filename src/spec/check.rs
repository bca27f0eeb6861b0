//! Checks shared by the resolvers of case and study files: finite and
//! positive numbers, and TOML errors rewritten to say what was expected.

use crate::error::{Error, Result};
use std::path::Path;

/// `v` if it is finite and > 0, else an error naming `field` and `unit`.
pub fn finite_positive(path: &Path, field: &str, v: f64, unit: &str) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(Error::config(
            path,
            format!("{field} = {v}: expected a positive finite value in {unit}"),
        ))
    }
}

/// Ok when every value is finite, else an error naming `field`.
pub fn finite(path: &Path, field: &str, v: &[f64]) -> Result<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Error::config(
            path,
            format!("{field}: expected finite numbers, got {v:?}"),
        ))
    }
}

/// The largest input file (case, study, trials) read as text, bytes.
pub const MAX_INPUT_BYTES: u64 = 16 << 20;

/// Read an input file as text, refusing files larger than
/// [`MAX_INPUT_BYTES`] (a case, study or trials file is a few kB; a larger
/// one is a wrong path, e.g. `/dev/zero`) and files that are not UTF-8.
pub fn read_input(path: &Path) -> Result<String> {
    use std::io::Read;
    let f = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut text = String::new();
    let n = f
        .take(MAX_INPUT_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::InvalidData => Error::config(
                path,
                "not a text file (invalid UTF-8): expected a TOML file",
            ),
            _ => Error::io(path, e),
        })?;
    if n as u64 > MAX_INPUT_BYTES {
        return Err(Error::config(
            path,
            format!(
                "larger than {} MB: expected a TOML input file of a few kB (is this the right path?)",
                MAX_INPUT_BYTES >> 20
            ),
        ));
    }
    Ok(text)
}

/// What each alternative-form (untagged) field of the input files expects,
/// by the type's name in serde's message.
const UNTAGGED: [(&str, &str); 5] = [
    (
        "RawInertia",
        "expected an inertia tensor in kg m^2: [Ixx, Iyy, Izz] or a 3x3 matrix [[..], [..], [..]]",
    ),
    (
        "RawTorqueLimits",
        "expected torque limits in N m: [x, y] (symmetric) or [[min, max], [min, max]]",
    ),
    (
        "RawHeadings",
        "expected headings_deg as a list [180.0, 150.0, ...] or a range { from, to, step }",
    ),
    (
        "RawRao",
        "expected ship.rao as \"builtin:frigate\", \"builtin:frigate-panel\", { file, format, ... } or { particulars = { ... } }",
    ),
    (
        "RawSpectrum",
        "expected seaway.spectrum as \"bretschneider\", \"jonswap\", { jonswap = { gamma } } or { ochi-hubble = { ... } }",
    ),
];

/// A TOML error of an input file as a message for the user: serde's
/// "did not match any variant of untagged enum X" becomes what the field
/// expects (the line and column of the TOML message are kept).
pub fn explain_toml_error(e: &toml::de::Error) -> String {
    let text = e.to_string();
    for (name, expected) in UNTAGGED {
        let needle = format!("data did not match any variant of untagged enum {name}");
        if text.contains(&needle) {
            return text.replace(&needle, expected);
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    struct T {
        inertia: crate::spec::raw::RawInertia,
    }

    #[test]
    fn untagged_errors_say_what_is_expected() {
        let e = toml::from_str::<T>("inertia = \"heavy\"").unwrap_err();
        let m = explain_toml_error(&e);
        assert!(m.contains("expected an inertia tensor"), "{m}");
        assert!(!m.contains("untagged"), "{m}");
        assert!(m.contains("line 1"), "{m}");
    }

    #[test]
    fn positive_and_finite_checks_name_the_field() {
        let p = Path::new("c.toml");
        assert!(finite_positive(p, "run.dt", 0.1, "s").is_ok());
        let e = finite_positive(p, "run.dt", -1.0, "s")
            .unwrap_err()
            .to_string();
        assert!(e.contains("run.dt = -1") && e.contains("c.toml"), "{e}");
        assert!(finite(p, "x", &[1.0, f64::NAN]).is_err());
    }
}
