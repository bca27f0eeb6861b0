//! PDStrip section offset files: the built-in frigate's offsets written in
//! PDStrip's format (z from a baseline below the keel, list-directed
//! layout) read back to the hull of the toolkit's CSV; malformed files
//! refused with the line.

use approx::assert_relative_eq;
use shipmotion::strip::hull::Hull;
use shipmotion::strip::pdstrip::parse_pdstrip_sections;
use std::path::PathBuf;

fn frigate_csv() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/hull/frigate-sections.csv")
}

/// One section of the CSV: `(section, x, [(y, z)])`.
type CsvSection = (String, f64, Vec<(f64, f64)>);

/// The rows of the toolkit's sections CSV, by section.
fn csv_sections() -> Vec<CsvSection> {
    let text = std::fs::read_to_string(frigate_csv()).unwrap();
    let mut out: Vec<CsvSection> = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let (x, y, z): (f64, f64, f64) = (
            f[1].parse().unwrap(),
            f[3].parse().unwrap(),
            f[4].parse().unwrap(),
        );
        match out.last_mut() {
            Some(s) if s.0 == f[0] => s.2.push((y, z)),
            _ => out.push((f[0].to_string(), x, vec![(y, z)])),
        }
    }
    out
}

/// The PDStrip offset file of the frigate, its z measured up from a
/// baseline `zwl` below the waterline; `per_line` values a line (the y and
/// z lists wrapped as PDStrip's own files are), a remark after the counts.
fn frigate_pdstrip(zwl: f64, per_line: usize) -> String {
    let secs = csv_sections();
    let mut s = format!("{} T 4.9   ns, sym, reference draught\n", secs.len());
    for (_, x, pts) in &secs {
        s.push_str(&format!("{x} {} 0   x, nk, ngap\n", pts.len()));
        let ys: Vec<String> = pts.iter().map(|p| format!("{:.6}", p.0)).collect();
        let zs: Vec<String> = pts.iter().map(|p| format!("{:.6}", p.1 + zwl)).collect();
        for list in [ys, zs] {
            for chunk in list.chunks(per_line) {
                s.push_str(&chunk.join(" "));
                s.push('\n');
            }
        }
    }
    s
}

#[test]
fn pdstrip_frigate_reads_back_to_the_csv_hull() {
    let csv = Hull::read_csv(frigate_csv()).unwrap();
    for (zwl, per_line) in [(4.9, 8), (0.0, 17), (12.5, 5)] {
        let text = frigate_pdstrip(zwl, per_line);
        let (_, found) = parse_pdstrip_sections(&text, "frigate.pdstrip").unwrap();
        assert_relative_eq!(found, zwl, epsilon = 1e-12);
        let pd = Hull::parse_pdstrip(&text, "frigate.pdstrip").unwrap();
        assert_eq!(pd.sections().len(), csv.sections().len());
        for (a, b) in pd.sections().iter().zip(csv.sections()) {
            assert_relative_eq!(a.x, b.x, epsilon = 1e-12);
            assert_eq!(a.points.len(), b.points.len(), "section at x = {}", a.x);
            for (p, q) in a.points.iter().zip(&b.points) {
                // Six decimals of the baseline shift: exact to rounding.
                assert_relative_eq!(p[0], q[0], epsilon = 1e-9);
                assert_relative_eq!(p[1], q[1], epsilon = 1e-9);
            }
            assert_relative_eq!(a.area(), b.area(), epsilon = 1e-8);
        }
        assert_relative_eq!(pd.volume(), csv.volume(), max_relative = 1e-10);
        assert_relative_eq!(pd.draught(), csv.draught(), epsilon = 1e-9);
        assert_relative_eq!(pd.beam(), csv.beam(), epsilon = 1e-9);
    }
}

#[test]
fn pdstrip_list_directed_forms_are_read() {
    // A box barge, L 20, B 4, T 2, three stations; commas, `r*v`,
    // Fortran exponents and logicals, remarks after the values.
    let text = "3,.true., 2.0  three sections / remark: 2*T is not read\n\
                -10 3 0\n0 2 2\n0 0 2D0   z (a remark after the read's last value)\n\
                0.0 3 0\n0 2*2\n0 0 2\n\
                1.0E1 3 0\n0 2 2 0 0 2\n";
    let hull = Hull::parse_pdstrip(text, "box.pdstrip").unwrap();
    assert_relative_eq!(hull.volume(), 20.0 * 4.0 * 2.0, max_relative = 1e-12);
    assert_relative_eq!(hull.sections()[0].draught(), 2.0, epsilon = 1e-12);
    assert_eq!(hull.sections()[2].label, "3");
}

/// `text`'s error, which must name `file:line` and contain `needle`.
fn refused(text: &str, line: usize, needle: &str) {
    let e = Hull::parse_pdstrip(text, "g.pdstrip")
        .expect_err(needle)
        .to_string();
    assert!(
        e.starts_with(&format!("g.pdstrip:{line}:")) && e.contains(needle),
        "{needle:?} at line {line} in {e}"
    );
}

#[test]
fn malformed_pdstrip_files_are_refused_with_their_line() {
    let sec = |x: f64| format!("{x} 3 0\n0 2 2\n0 0 2\n");
    let body = format!("{}{}", sec(0.0), sec(10.0));
    refused(&format!("3 F 2.0\n{}{body}", sec(-10.0)), 1, "sym = F");
    refused(
        &format!("3 T 2.0\n{}{body}", sec(-10.0)).replace("T 2.0", "T -1"),
        1,
        "T = -1",
    );
    refused("3 X 2.0\n", 1, "expected a logical");
    refused("3.5 T 2.0\n", 1, "ns (number of sections) = `3.5`");
    refused(
        &format!("3 T 2.0\n-10 3 1 2\n0 2 2\n0 0 2\n{body}"),
        2,
        "ngap = 1: sections with gaps",
    );
    refused(
        &format!("3 T 2.0\n-10 3 0\n0 2 two\n0 0 2\n{body}"),
        3,
        "y3 = `two`",
    );
    // Ends in the middle of the last section's z values.
    refused(
        &format!("3 T 2.0\n{}{}10 3 0\n0 2 2\n0 0\n", sec(-10.0), sec(0.0)),
        10,
        "ends while reading section 3",
    );
    // First y off the centreline; last z off the waterline; submerged.
    refused(
        &format!("3 T 2.0\n-10 3 0\n0.5 2 2\n0 0 2\n{body}"),
        3,
        "first y = 0.5",
    );
    refused(
        &format!(
            "3 T 2.0\n{}{}10 3 0\n0 2 2\n0 0 2.5\n",
            sec(-10.0),
            sec(0.0)
        ),
        10,
        "last z = 2.5 differs from the waterline z = 2",
    );
    refused(
        &format!("3 T 2.0\n{}{}10 3 0\n0 2 0\n0 0 1\n", sec(-10.0), sec(0.0)),
        9,
        "fully submerged",
    );
    refused(&format!("3 T 2.0\n{}/\n", sec(-10.0)), 5, "`/`");
    // What the toolkit's hull checks refuse, named by the line of the point.
    refused(
        &format!("3 T 2.0\n{}{}0 3 0\n0 2 2\n0 0 2\n", sec(-10.0), sec(0.0)),
        9,
        "hull section `3`",
    );
}
