//! The random-phase seeds of the records: derived from the study's base
//! seed and a condition's keys (sea condition label, heading, speed, record
//! number), not from its position in the case matrix, so adding a station or
//! a heading does not change the records of the others, and `mii run` with
//! `[motion] generate` reproduces a sweep case exactly.

/// A key value as text in ids and seeds: the shortest round-trip form
/// (`150` -> "150", `7.5` -> "7.5").
pub fn fmt_num(x: f64) -> String {
    // Shortest round-trip form: 150 -> "150", 7.5 -> "7.5".
    format!("{x}")
}

/// FNV-1a, 64 bit: a stable hash of text (independent of platform and Rust
/// version, unlike `std`'s hasher).
pub fn fnv1a(text: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.as_bytes() {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// SplitMix64 finaliser: spreads the bits of a hash.
pub fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The random-phase seed of record `k` (0-based) of a condition with the
/// given keys, from the study's base seed.
pub fn record_seed(base: u64, sea_label: &str, heading_deg: f64, speed_kn: f64, k: u32) -> u64 {
    mix(base
        ^ fnv1a(&format!(
            "{sea_label}|{}|{}|{k}",
            fmt_num(heading_deg),
            fmt_num(speed_kn)
        )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_known_values() {
        // Published FNV-1a 64 test vectors.
        assert_eq!(fnv1a(""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a("a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a("foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn seeds_depend_on_keys_not_positions() {
        let a = record_seed(1, "5", 150.0, 15.0, 0);
        assert_eq!(a, record_seed(1, "5", 150.0, 15.0, 0));
        assert_ne!(a, record_seed(1, "5", 165.0, 15.0, 0));
        assert_ne!(a, record_seed(2, "5", 150.0, 15.0, 0));
        assert_ne!(a, record_seed(1, "5", 150.0, 15.0, 1));
    }
}
