//! The lossless form of a condition's results: what every output of a sweep
//! is made of ([`ConditionRecord`]), and its binary encoding.
//!
//! A sweep lowers each condition's [`CaseResult`]s to a record (the
//! `cases.csv` row of each case as typed cells, whether it failed, and its
//! criterion ratios) and hands the records, in condition order, to the one
//! output pipeline ([`super::Pipeline`]). A part (`--shard`) and a checkpoint
//! store the same records, encoded here; `mii merge` and `--resume` decode
//! them and replay them through the same pipeline, so the outputs are the
//! bytes a single uninterrupted run writes.
//!
//! Encoding (little endian): per condition `u64` index, `u32` cases; per
//! case `u8` failed, `u16` ratios, each `u16` criterion index and `u64` bits
//! of the ratio, `u16` cells, each a tag byte (0 null, 1 f64 bits, 2 u64, 3
//! i64, 4 false, 5 true, 6 text: `u32` length and UTF-8 bytes). Floats are
//! stored as their bits: nothing is rounded.

use super::*;

/// One field of a `cases.csv` row, owned.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Cell {
    Null,
    F64(f64),
    U64(u64),
    I64(i64),
    Bool(bool),
    Str(String),
}

impl Cell {
    /// The cell as a CSV value.
    pub(crate) fn value(&self) -> Value<'_> {
        match self {
            Cell::Null => Value::Null,
            Cell::F64(x) => Value::F64(*x),
            Cell::U64(x) => Value::U64(*x),
            Cell::I64(x) => Value::I64(*x),
            Cell::Bool(x) => Value::Bool(*x),
            Cell::Str(s) => Value::Str(s),
        }
    }
}

/// What the outputs take from one case.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct CaseRecord {
    /// Its `cases.csv` row.
    pub(crate) cells: Vec<Cell>,
    /// The case failed (it does not count in the operability).
    pub(crate) failed: bool,
    /// Its criterion ratios ([`compact`]).
    pub(crate) ratios: Vec<(u16, f64)>,
}

/// What the outputs take from one condition: its cases in
/// [`matrix::cases_of`] order.
#[derive(Clone, Debug, PartialEq)]
pub struct ConditionRecord {
    /// The condition's index in the study's condition list.
    pub condition: usize,
    pub(crate) cases: Vec<CaseRecord>,
}

impl ConditionRecord {
    /// Lowers the results of one condition (as [`super::super::run_blocks`]
    /// hands them on).
    pub(crate) fn lower(study: &Study, results: &[CaseResult]) -> Result<Self> {
        let condition = results
            .first()
            .map(|r| r.condition)
            .ok_or_else(|| Error::Internal("a condition without cases".into()))?;
        let cases = results
            .iter()
            .map(|r| {
                Ok(CaseRecord {
                    cells: case_cells(study, r)?,
                    failed: r.error.is_some(),
                    ratios: if r.error.is_some() {
                        vec![]
                    } else {
                        compact(study, &r.evaluation)
                    },
                })
            })
            .collect::<Result<_>>()?;
        Ok(Self { condition, cases })
    }

    /// Cases of the condition.
    pub fn cases(&self) -> usize {
        self.cases.len()
    }

    /// Cases of the condition that failed.
    pub fn failed(&self) -> usize {
        self.cases.iter().filter(|c| c.failed).count()
    }

    /// Appends the record's encoding to `out`.
    pub fn encode(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&(self.condition as u64).to_le_bytes());
        out.extend_from_slice(&(self.cases.len() as u32).to_le_bytes());
        for c in &self.cases {
            out.push(u8::from(c.failed));
            out.extend_from_slice(&(c.ratios.len() as u16).to_le_bytes());
            for (i, r) in &c.ratios {
                out.extend_from_slice(&i.to_le_bytes());
                out.extend_from_slice(&r.to_bits().to_le_bytes());
            }
            out.extend_from_slice(&(c.cells.len() as u16).to_le_bytes());
            for cell in &c.cells {
                match cell {
                    Cell::Null => out.push(0),
                    Cell::F64(x) => {
                        out.push(1);
                        out.extend_from_slice(&x.to_bits().to_le_bytes());
                    }
                    Cell::U64(x) => {
                        out.push(2);
                        out.extend_from_slice(&x.to_le_bytes());
                    }
                    Cell::I64(x) => {
                        out.push(3);
                        out.extend_from_slice(&x.to_le_bytes());
                    }
                    Cell::Bool(x) => out.push(if *x { 5 } else { 4 }),
                    Cell::Str(s) => {
                        out.push(6);
                        out.extend_from_slice(&(s.len() as u32).to_le_bytes());
                        out.extend_from_slice(s.as_bytes());
                    }
                }
            }
        }
    }

    /// Decodes one record from the front of `input` (advanced past it).
    /// The error says what is wrong (the caller names the file).
    pub fn decode(input: &mut &[u8]) -> std::result::Result<Self, String> {
        let mut r = Reader(input);
        let condition = usize::try_from(r.u64()?).map_err(|_| "condition index too large")?;
        let n = r.u32()? as usize;
        let mut cases = Vec::with_capacity(n.min(1 << 16));
        for _ in 0..n {
            let failed = match r.take(1)?[0] {
                0 => false,
                1 => true,
                b => return Err(format!("bad failed flag {b}")),
            };
            let nr = r.u16()? as usize;
            let mut ratios = Vec::with_capacity(nr);
            for _ in 0..nr {
                let i = r.u16()?;
                ratios.push((i, f64::from_bits(r.u64()?)));
            }
            let nc = r.u16()? as usize;
            let mut cells = Vec::with_capacity(nc);
            for _ in 0..nc {
                cells.push(match r.take(1)?[0] {
                    0 => Cell::Null,
                    1 => Cell::F64(f64::from_bits(r.u64()?)),
                    2 => Cell::U64(r.u64()?),
                    3 => Cell::I64(r.u64()? as i64),
                    4 => Cell::Bool(false),
                    5 => Cell::Bool(true),
                    6 => {
                        let len = r.u32()? as usize;
                        let b = r.take(len)?;
                        Cell::Str(
                            std::str::from_utf8(b)
                                .map_err(|_| "text that is not UTF-8")?
                                .to_string(),
                        )
                    }
                    t => return Err(format!("bad cell tag {t}")),
                });
            }
            cases.push(CaseRecord {
                cells,
                failed,
                ratios,
            });
        }
        Ok(Self { condition, cases })
    }
}

/// A cursor over encoded bytes.
struct Reader<'a, 'b>(&'b mut &'a [u8]);

impl<'a> Reader<'a, '_> {
    fn take(&mut self, n: usize) -> std::result::Result<&'a [u8], String> {
        if self.0.len() < n {
            return Err(format!(
                "ends inside a record ({n} bytes wanted, {} left)",
                self.0.len()
            ));
        }
        let all: &'a [u8] = self.0;
        let (head, tail) = all.split_at(n);
        *self.0 = tail;
        Ok(head)
    }
    fn u16(&mut self) -> std::result::Result<u16, String> {
        let b = self.take(2)?;
        Ok(u16::from_le_bytes([b[0], b[1]]))
    }
    fn u32(&mut self) -> std::result::Result<u32, String> {
        let mut a = [0u8; 4];
        a.copy_from_slice(self.take(4)?);
        Ok(u32::from_le_bytes(a))
    }
    fn u64(&mut self) -> std::result::Result<u64, String> {
        let mut a = [0u8; 8];
        a.copy_from_slice(self.take(8)?);
        Ok(u64::from_le_bytes(a))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_round_trip_bit_for_bit() {
        let rec = ConditionRecord {
            condition: 42,
            cases: vec![
                CaseRecord {
                    cells: vec![
                        Cell::Str("ss1/h0/v0/a,\"b\"".into()),
                        Cell::Null,
                        Cell::F64(-0.0),
                        Cell::F64(0.1 + 0.2),
                        Cell::F64(f64::MIN_POSITIVE / 3.0),
                        Cell::U64(u64::MAX),
                        Cell::I64(-7),
                        Cell::Bool(true),
                        Cell::Bool(false),
                        Cell::Str(String::new()),
                    ],
                    failed: false,
                    ratios: vec![(0, 1e-300), (3, 2.5)],
                },
                CaseRecord {
                    cells: vec![Cell::Str("why".into())],
                    failed: true,
                    ratios: vec![],
                },
            ],
        };
        let mut b = vec![];
        rec.encode(&mut b);
        rec.encode(&mut b);
        let mut s = &b[..];
        for _ in 0..2 {
            let d = ConditionRecord::decode(&mut s).unwrap();
            assert_eq!(d, rec);
            let bits = |r: &ConditionRecord| -> Vec<u64> {
                r.cases[0]
                    .cells
                    .iter()
                    .filter_map(|c| match c {
                        Cell::F64(x) => Some(x.to_bits()),
                        _ => None,
                    })
                    .collect()
            };
            assert_eq!(bits(&d), bits(&rec));
        }
        assert!(s.is_empty());
        // Every truncation is an error, never a panic.
        for cut in 0..b.len() / 2 {
            let mut s = &b[..cut];
            assert!(ConditionRecord::decode(&mut s).is_err(), "cut at {cut}");
        }
    }
}
