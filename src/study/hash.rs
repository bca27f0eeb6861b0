//! The digest of a resolved study: what sweep parts and checkpoints carry so
//! that a merge or a resume refuses results of another study.
//!
//! The digest is SHA-256 over the mii version and the `Debug` text of the
//! resolved [`Study`] (every field, floats in their round-trip spelling, the
//! study's path as given and the labels of its input files included: all of
//! it can reach the outputs). It is streamed into the hasher, never held as
//! text. It identifies a study within one mii version; it is not a stable
//! identifier across versions (the version is part of it).

use super::Study;
use sha2::{Digest, Sha256};
use std::fmt::Write as _;

/// `fmt::Write` into a SHA-256 state.
struct HashWriter(Sha256);

impl std::fmt::Write for HashWriter {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        self.0.update(s.as_bytes());
        Ok(())
    }
}

/// Lower-case hexadecimal of `bytes`.
pub fn hex(bytes: &[u8]) -> String {
    let mut s = String::with_capacity(2 * bytes.len());
    for b in bytes {
        let _ = write!(s, "{b:02x}");
    }
    s
}

/// SHA-256 of `bytes`, in hexadecimal.
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

impl Study {
    /// The study's digest (see the module documentation), 64 hex digits.
    pub fn digest(&self) -> String {
        let mut w = HashWriter(Sha256::new());
        // Writing into the hasher cannot fail.
        let _ = write!(w, "mii {}\n{self:?}", env!("CARGO_PKG_VERSION"));
        hex(&w.0.finalize())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_digest_is_stable_and_sees_every_field() {
        let a = Study::builtin_default().unwrap();
        let b = Study::builtin_default().unwrap();
        assert_eq!(a.digest(), b.digest());
        assert_eq!(a.digest().len(), 64);
        let mut c = a.clone();
        c.heading_weights[0] = f64::from_bits(c.heading_weights[0].to_bits() + 1);
        assert_ne!(a.digest(), c.digest(), "one ulp of one weight");
        let mut d = a.clone();
        d.path = Some("elsewhere.toml".into());
        assert_ne!(
            a.digest(),
            d.digest(),
            "the study's label is in summary.json"
        );
    }

    #[test]
    fn sha256_of_a_known_text() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
