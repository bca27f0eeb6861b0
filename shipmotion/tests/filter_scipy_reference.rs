//! The zero-phase Butterworth filter against scipy references committed in
//! `tests/data/filter/` (written by `scripts/calibration/filter_reference.py`;
//! this test needs no Python).

use shipmotion::filter::Butterworth;
use std::collections::BTreeMap;

fn data(name: &str) -> String {
    let p = format!("{}/tests/data/filter/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{p}: {e}"))
}

/// Parameters of a case: order, cutoff, sample rate.
fn case_params(name: &str) -> (usize, f64, f64) {
    let text = data("butter_coefficients.csv");
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f[0] == name {
            return (
                f[1].parse().unwrap(),
                f[2].parse().unwrap(),
                f[3].parse().unwrap(),
            );
        }
    }
    panic!("no case {name}");
}

/// `butter`'s transfer function per case: (b, a).
fn coefficients() -> BTreeMap<String, (Vec<f64>, Vec<f64>)> {
    let mut out: BTreeMap<String, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    for line in data("butter_coefficients.csv").lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let e = out.entry(f[0].to_string()).or_default();
        let v: f64 = f[6].parse().unwrap();
        match f[4] {
            "b" => e.0.push(v),
            "a" => e.1.push(v),
            k => panic!("kind {k}"),
        }
    }
    out
}

/// Column name -> values of the reference signal file.
fn reference() -> BTreeMap<String, Vec<f64>> {
    let text = data("butter_reference.csv");
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    for line in lines {
        for (c, v) in cols.iter_mut().zip(line.split(',')) {
            c.push(v.parse().unwrap());
        }
    }
    header.into_iter().zip(cols).collect()
}

/// The design expands to scipy's `butter(order, cutoff, fs=fs)` coefficients.
#[test]
fn transfer_function_matches_scipy_butter() {
    let coefs = coefficients();
    assert_eq!(coefs.len(), 9);
    for (name, (b_ref, a_ref)) in &coefs {
        let (order, fc, fs) = case_params(name);
        let f = Butterworth::low_pass(order, fc, fs).unwrap();
        let (b, a) = f.transfer_function();
        assert_eq!(b.len(), b_ref.len());
        assert_eq!(a.len(), a_ref.len());
        let scale = a_ref.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (x, y) in b.iter().zip(b_ref).chain(a.iter().zip(a_ref)) {
            assert!(
                (x - y).abs() <= 1e-12 * scale,
                "{name}: {x} vs scipy {y} (scale {scale})"
            );
        }
    }
}

/// `filtfilt` matches scipy to 1e-9 at every sample, the padded edges
/// included, for orders 1 to 8 (order 8 at f_c/f_s = 0.01 against scipy's
/// second-order-section evaluation with the same padding, where scipy's
/// transfer-function form is itself off by 1e-4).
#[test]
fn filtfilt_matches_scipy_to_1e_9_edges_included() {
    let r = reference();
    let x = &r["x"];
    assert_eq!(x.len(), 600);
    let mut checked = 0;
    for (name, y_ref) in r.iter().filter(|(k, _)| *k != "t" && *k != "x") {
        let (order, fc, fs) = case_params(name);
        let f = Butterworth::low_pass(order, fc, fs).unwrap();
        let y = f.filtfilt(x).unwrap();
        let worst = y
            .iter()
            .zip(y_ref)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        eprintln!("{name}: max deviation from scipy {worst:.2e}");
        assert!(worst < 1e-9, "{name}: max deviation {worst:e}");
        // The edges really are away from the raw signal (the padding is tested).
        assert!((y[0] - x[0]).abs() > 1e-6 || (y[599] - x[599]).abs() > 1e-6);
        for k in [0, 1, 2, 597, 598, 599] {
            assert!((y[k] - y_ref[k]).abs() < 1e-9, "{name} edge sample {k}");
        }
        checked += 1;
    }
    assert_eq!(checked, 9);
}
