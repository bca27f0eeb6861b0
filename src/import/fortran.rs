//! The record reader shared by the legacy input files (`psm3d.inp`,
//! `grm3d.inp`, `depsm.inp`): Fortran list-directed records, each a line of
//! values followed by a free-text label, grouped under `*** ... ***` section
//! headers, read one record at a time with line numbers for messages.
//!
//! # What a record holds
//!
//! * Values are separated by blanks or commas. Numbers follow Fortran: `d`/`D`
//!   exponents (`1.d6`), `r*v` repeat counts (`3*0.` is three zeros).
//! * A record's values end at its first non-numeric token: that token and
//!   the rest of the line are the label.
//! * A read that needs more values than the record holds, on a record
//!   without a label, continues on the next line (as a Fortran `READ` does);
//!   values past those needed are ignored (a `READ` discards the rest of the
//!   record).
//! * A character value (a file name) is the record's first blank- or
//!   comma-delimited token, or a `'...'` / `"..."` quoted string.
//!
//! # Damage of the source report's printed samples
//!
//! The report's samples survive only as scanned text, and the scan damaged
//! them. Each repair below is narrow, so a file that is plainly wrong still
//! fails with a message:
//!
//! * A lone `.` token ends the number before it, split off by the scan:
//!   `1 .` reads as `1.`, and a run of bare digit tokens just before a lone
//!   `.` is one number (`7 8 .` reads as `78.`, a mass of 78 kg; the scan
//!   put blanks between the characters).
//! * A token made only of whole numbers each ending in a decimal point is
//!   that many numbers run together: `0.0.0.0.` reads as four zeros, and
//!   `-90.90.` as -90 and 90. (A token like `1.5.2.` thus reads as 1, 5
//!   and 2; the samples write every value this way.)
//! * The letter `O` in an exponent is a zero: `6.44dO` reads as `6.44d0`.
//! * A section header may have lost one of its `***` (`Model orientation
//!   ***`): a line beginning or ending with `***` is a header.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// True when `line` is a `*** ... ***` section header (one side of `***`
/// may be missing).
pub(crate) fn is_header(line: &str) -> bool {
    let t = line.trim();
    t.starts_with("***") || t.ends_with("***")
}

/// Parse one Fortran number, with `d`/`D` exponents and a scanned `O` in
/// the exponent read as a zero. `None` when the token is not a number.
fn number(tok: &str) -> Option<f64> {
    if !tok.starts_with(|c: char| c.is_ascii_digit() || c == '.' || c == '-' || c == '+') {
        return None;
    }
    let s = tok.to_ascii_lowercase().replace('d', "e");
    let s = match s.split_once('e') {
        Some((mantissa, exponent)) => format!("{mantissa}e{}", exponent.replace('o', "0")),
        None => s,
    };
    s.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Whole numbers run together, each ending in a decimal point
/// (`0.0.0.0.`, `-90.90.`): the numbers, when `tok` is two or more of them.
fn run_together(tok: &str) -> Option<Vec<f64>> {
    if tok.matches('.').count() < 2 || !tok.ends_with('.') {
        return None;
    }
    let mut out = Vec::new();
    for group in tok.split_inclusive('.') {
        let digits = group.strip_suffix('.')?.trim_start_matches(['-', '+']);
        let signs = group.len() - 1 - digits.len();
        if digits.is_empty() || signs > 1 || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
        out.push(group.parse::<f64>().ok()?);
    }
    Some(out)
}

/// Parse one Fortran list-directed token: `v` or `r*v`, with `d`/`D`
/// exponents, or numbers run together by the scan. `None` for a
/// non-numeric token (a label).
pub(crate) fn fortran_values(tok: &str) -> Option<Vec<f64>> {
    if let Some((r, v)) = tok.split_once('*') {
        let count: usize = r.parse().ok().filter(|c| *c > 0)?;
        let value = number(v)?;
        return Some(vec![value; count]);
    }
    match number(tok) {
        Some(v) => Some(vec![v]),
        None => run_together(tok),
    }
}

/// The tokens of a line with their byte offsets, a scanned `7 8 .` joined
/// into `78.`.
fn tokens(line: &str) -> Vec<(usize, String)> {
    let mut raw: Vec<(usize, &str)> = Vec::new();
    let mut start = None;
    for (i, c) in line.char_indices() {
        let sep = c.is_whitespace() || c == ',';
        match (sep, start) {
            (true, Some(s)) => {
                raw.push((s, &line[s..i]));
                start = None;
            }
            (false, None) => start = Some(i),
            _ => {}
        }
    }
    if let Some(s) = start {
        raw.push((s, &line[s..]));
    }
    let bare = |t: &str, first: bool| {
        let d = if first {
            t.trim_start_matches(['-', '+'])
        } else {
            t
        };
        !d.is_empty() && d.len() + 1 >= t.len() && d.bytes().all(|b| b.is_ascii_digit())
    };
    let mut out = Vec::with_capacity(raw.len());
    let mut i = 0;
    while i < raw.len() {
        let mut j = i;
        while j < raw.len() && bare(raw[j].1, j == i) {
            j += 1;
        }
        if j > i && j < raw.len() && raw[j].1 == "." {
            let joined: String = raw[i..j].iter().map(|t| t.1).collect();
            out.push((raw[i].0, format!("{joined}.")));
            i = j + 1;
        } else {
            out.push((raw[i].0, raw[i].1.to_string()));
            i += 1;
        }
    }
    out
}

/// The values of one line and its label (the text from the first
/// non-numeric token on, `None` when there is none).
pub(crate) fn scan(line: &str) -> (Vec<f64>, Option<&str>) {
    let mut values = Vec::new();
    for (at, tok) in tokens(line) {
        match fortran_values(&tok) {
            Some(v) => values.extend(v),
            None => return (values, Some(line[at..].trim())),
        }
    }
    (values, None)
}

/// Record-by-record reader of a legacy file, with line numbers for messages.
pub(crate) struct Records<'a> {
    lines: Vec<&'a str>,
    next: usize,
    last_line: usize,
    origin: PathBuf,
}

impl<'a> Records<'a> {
    /// A reader of `text`; `origin` names the file in messages.
    pub(crate) fn new(text: &'a str, origin: &Path) -> Self {
        Self {
            lines: text.lines().collect(),
            next: 0,
            last_line: 0,
            origin: origin.to_path_buf(),
        }
    }

    /// The 1-based number of the line read last.
    pub(crate) fn last_line(&self) -> usize {
        self.last_line
    }

    /// An error about the line read last.
    pub(crate) fn error(&self, message: String) -> Error {
        self.error_at(self.last_line, message)
    }

    /// An error about line `line` (1-based).
    pub(crate) fn error_at(&self, line: usize, message: String) -> Error {
        Error::config(&self.origin, format!("line {line}: {message}"))
    }

    /// The index of the next non-blank line, if any.
    fn peek_index(&self) -> Option<usize> {
        (self.next..self.lines.len()).find(|i| !self.lines[*i].trim().is_empty())
    }

    /// The next non-blank line without reading it.
    pub(crate) fn peek(&self) -> Option<&'a str> {
        self.peek_index().map(|i| self.lines[i])
    }

    /// The next non-blank line.
    pub(crate) fn line(&mut self, what: &str) -> Result<&'a str> {
        match self.peek_index() {
            Some(i) => {
                self.next = i + 1;
                self.last_line = i + 1;
                Ok(self.lines[i])
            }
            None => {
                self.next = self.lines.len();
                self.last_line = self.lines.len();
                Err(self.error(format!("the file ends before {what}")))
            }
        }
    }

    /// True when the next non-blank line is the header of a section whose
    /// title contains `keyword` (lower case).
    pub(crate) fn at_section(&self, keyword: &str) -> bool {
        self.peek()
            .is_some_and(|l| is_header(l) && l.to_ascii_lowercase().contains(keyword))
    }

    /// A `*** ... ***` header containing `keyword` (lower case).
    pub(crate) fn section(&mut self, keyword: &str) -> Result<()> {
        let l = self.line(&format!("the '*** {keyword} ***' section"))?;
        let t = l.trim();
        if is_header(t) && t.to_ascii_lowercase().contains(keyword) {
            Ok(())
        } else {
            Err(self.error(format!(
                "expected the '*** {keyword} ... ***' section header, found '{t}'"
            )))
        }
    }

    /// `n` numbers, from this record and, if it has no label, the next ones.
    pub(crate) fn numbers(&mut self, n: usize, what: &str) -> Result<Vec<f64>> {
        let mut out = Vec::with_capacity(n);
        loop {
            let l = self.line(what)?;
            if is_header(l) {
                return Err(self.error(format!(
                    "expected {n} numbers for {what}, found {} before the section header '{}'",
                    out.len(),
                    l.trim()
                )));
            }
            let (values, label) = scan(l);
            out.extend(values);
            if out.len() >= n {
                out.truncate(n);
                return Ok(out);
            }
            if label.is_some() {
                return Err(self.error(format!(
                    "expected {n} numbers for {what}, found {} before '{}'",
                    out.len(),
                    l.trim()
                )));
            }
        }
    }

    /// Between `min` and `max` numbers from one record (more are ignored).
    pub(crate) fn numbers_between(
        &mut self,
        min: usize,
        max: usize,
        what: &str,
    ) -> Result<Vec<f64>> {
        let l = self.line(what)?;
        let (mut v, _) = if is_header(l) {
            (Vec::new(), None)
        } else {
            scan(l)
        };
        v.truncate(max);
        if v.len() < min {
            let expected = if min == max {
                format!("{min}")
            } else {
                format!("{min} to {max}")
            };
            return Err(self.error(format!(
                "expected {expected} numbers for {what}, found {} in '{}'",
                v.len(),
                l.trim()
            )));
        }
        Ok(v)
    }

    /// The values of the records up to and including the first one whose
    /// label contains `keyword` (lower case); a record with another label,
    /// or a section header, before it is an error.
    pub(crate) fn through_label(&mut self, keyword: &str, what: &str) -> Result<Vec<f64>> {
        let mut out = Vec::new();
        loop {
            let l = self.line(what)?;
            if is_header(l) {
                return Err(self.error(format!(
                    "expected the values of {what} up to the record labelled '{keyword}', \
                     found the section header '{}'",
                    l.trim()
                )));
            }
            let (values, label) = scan(l);
            out.extend(values);
            match label {
                None => {}
                Some(t) if t.to_ascii_lowercase().contains(keyword) => return Ok(out),
                Some(t) => {
                    return Err(self.error(format!(
                        "expected the values of {what} up to the record labelled '{keyword}', \
                         found the label '{t}'"
                    )));
                }
            }
        }
    }

    /// `n` integers (see [`Self::numbers`]).
    pub(crate) fn integers(&mut self, n: usize, what: &str) -> Result<Vec<i64>> {
        let v = self.numbers(n, what)?;
        self.to_integers(&v, what)
    }

    /// Between 1 and `n` integers from one record.
    pub(crate) fn integers_up_to(&mut self, n: usize, what: &str) -> Result<Vec<i64>> {
        let v = self.numbers_between(1, n, what)?;
        self.to_integers(&v, what)
    }

    fn to_integers(&self, v: &[f64], what: &str) -> Result<Vec<i64>> {
        v.iter()
            .map(|x| {
                if x.fract() == 0.0 && x.abs() < 1e9 {
                    Ok(*x as i64)
                } else {
                    Err(self.error(format!("{x} for {what}; expected an integer")))
                }
            })
            .collect()
    }

    /// A character value: the record's first token, or a quoted string.
    pub(crate) fn word(&mut self, what: &str) -> Result<String> {
        let l = self.line(what)?;
        let t = l.trim();
        if is_header(t) {
            return Err(self.error(format!("expected {what}, found the section header '{t}'")));
        }
        Ok(first_word(t).to_string())
    }

    /// A selector: the record's first token, an integer code or a name
    /// (case-insensitive), one of `options` (`(code, name)`). The code of
    /// the option chosen.
    pub(crate) fn choice(&mut self, what: &str, options: &[(i64, &str)]) -> Result<i64> {
        let l = self.line(what)?;
        let t = l.trim();
        let listed = options
            .iter()
            .map(|(c, n)| format!("{c} ({n})"))
            .collect::<Vec<_>>()
            .join(", ");
        if is_header(t) {
            return Err(self.error(format!(
                "expected {what}: one of {listed}; found the section header '{t}'"
            )));
        }
        let w = first_word(t);
        let found = match fortran_values(w).as_deref() {
            Some([x]) if x.fract() == 0.0 && x.abs() < 1e9 => {
                options.iter().find(|(c, _)| *c == *x as i64)
            }
            Some(_) => None,
            _ => options.iter().find(|(_, n)| n.eq_ignore_ascii_case(w)),
        };
        found
            .map(|(c, _)| *c)
            .ok_or_else(|| self.error(format!("{what} '{w}': expected one of {listed}")))
    }
}

/// The first blank- or comma-delimited token of `t`, or its leading
/// `'...'` / `"..."` string without the quotes.
fn first_word(t: &str) -> &str {
    for q in ['\'', '"'] {
        if let Some(rest) = t.strip_prefix(q) {
            return rest.split(q).next().unwrap_or(rest);
        }
    }
    t.split(|c: char| c.is_whitespace() || c == ',')
        .next()
        .unwrap_or(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fortran_numbers() {
        assert_eq!(fortran_values("1.d6"), Some(vec![1e6]));
        assert_eq!(fortran_values("-1.D-2"), Some(vec![-0.01]));
        assert_eq!(fortran_values("3*0."), Some(vec![0.0; 3]));
        assert_eq!(fortran_values(".5"), Some(vec![0.5]));
        assert_eq!(fortran_values("0"), Some(vec![0.0]));
        assert_eq!(fortran_values("mass"), None);
        assert_eq!(fortran_values("dof"), None);
        assert_eq!(fortran_values("Rab(x,y,z)"), None);
        assert_eq!(fortran_values("."), None);
        assert_eq!(fortran_values("-"), None);
    }

    #[test]
    fn scan_damage_is_repaired() {
        assert_eq!(fortran_values("6.44dO"), Some(vec![6.44]));
        assert_eq!(fortran_values("0.0.0.0."), Some(vec![0.0; 4]));
        assert_eq!(
            fortran_values("-90.90.-90.90."),
            Some(vec![-90.0, 90.0, -90.0, 90.0])
        );
        assert_eq!(
            fortran_values("1.5.2"),
            None,
            "ambiguous without the final point"
        );
        assert_eq!(fortran_values("1..2."), None);
        assert_eq!(scan("    7 8 ."), (vec![78.0], None));
        assert_eq!(scan("1 ."), (vec![1.0], None));
        assert_eq!(scan("-1 2 ."), (vec![-12.0], None));
        assert_eq!(scan("1 1"), (vec![1.0, 1.0], None), "no point: two values");
        assert_eq!(
            scan("0.0.0.0. jointStiffness(2,2)"),
            (vec![0.0; 4], Some("jointStiffness(2,2)"))
        );
        assert_eq!(
            scan("0.2 1258.4 0.2 start time, end time, dt"),
            (vec![0.2, 1258.4, 0.2], Some("start time, end time, dt"))
        );
        assert_eq!(scan("1,2, 3 x"), (vec![1.0, 2.0, 3.0], Some("x")));
    }

    #[test]
    fn headers_and_words() {
        assert!(is_header("*** Model title ***"));
        assert!(is_header("    Model orientation ***"));
        assert!(is_header("*** Model orientation"));
        assert!(!is_header("0. orientation"));
        assert_eq!(first_word("Hotel-Port.txt motion"), "Hotel-Port.txt");
        assert_eq!(first_word("'my motion.txt' file"), "my motion.txt");
        assert_eq!(first_word("a.txt,b"), "a.txt");
    }

    #[test]
    fn records_continue_and_stop_at_labels() {
        let text = "1. 2.\n\n3. label\n4. 5. six\n*** Next ***\n";
        let mut r = Records::new(text, Path::new("f.inp"));
        assert_eq!(r.numbers(3, "three").unwrap(), vec![1.0, 2.0, 3.0]);
        assert_eq!(r.last_line(), 3);
        let e = r.numbers(3, "three more").unwrap_err().to_string();
        assert!(
            e.contains("f.inp") && e.contains("line 4") && e.contains("found 2"),
            "{e}"
        );
        assert!(r.at_section("next") && !r.at_section("other"));
        r.section("next").unwrap();
        let e = r.numbers(1, "x").unwrap_err().to_string();
        assert!(e.contains("ends before x"), "{e}");
    }

    #[test]
    fn through_label_reads_an_irregular_block() {
        let text = "0. 0. 0\n0. 0.\n0. jointStiffness(2,2)\n1. 2. jointDamping\n";
        let mut r = Records::new(text, Path::new("f.inp"));
        assert_eq!(r.through_label("stiffness", "k").unwrap(), vec![0.0; 6]);
        let e = r.through_label("limits", "l").unwrap_err().to_string();
        assert!(e.contains("line 4") && e.contains("jointDamping"), "{e}");
    }

    #[test]
    fn choices_by_code_or_name() {
        let text = "2 stability model\nPSM3D\nGRM4D\n";
        let mut r = Records::new(text, Path::new("f.inp"));
        let opts = [(1, "GRM3D"), (2, "PSM3D")];
        assert_eq!(r.choice("the model", &opts).unwrap(), 2);
        assert_eq!(r.choice("the model", &opts).unwrap(), 2);
        let e = r.choice("the model", &opts).unwrap_err().to_string();
        assert!(
            e.contains("line 3") && e.contains("1 (GRM3D), 2 (PSM3D)"),
            "{e}"
        );
    }
}
