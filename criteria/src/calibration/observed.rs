//! Observed MII events of a trial: the events CSV `t,station,kind`.
//!
//! One header line exactly `t,station,kind`, then one line per logged event:
//! the time (s, on the run's record clock), the station name (as in the
//! trials file) and the kind, one of `slide`, `tip_frontal`, `tip_sagittal`,
//! `yaw` or `unknown` (the observer could not say which). Times must not
//! decrease from one line to the next (two stations may log at the same
//! instant). Empty lines are skipped. A file with only the header is a valid,
//! empty log. Errors name the file, the line and the column.

use crate::error::{Error, Result};
use crate::events::Mode;
use serde::Serialize;
use std::fmt;

/// The exact header of an events CSV.
pub const EVENTS_HEADER: &str = "t,station,kind";

/// The four modes an observer can name, in the order used by the fit.
pub const INDEX_MODES: [Mode; 4] = [Mode::Slide, Mode::TipFrontal, Mode::TipSagittal, Mode::Yaw];

/// Position of `mode` in [`INDEX_MODES`] (`None` for the other modes).
pub fn index_mode_position(mode: Mode) -> Option<usize> {
    INDEX_MODES.iter().position(|m| *m == mode)
}

/// What the observer logged (serialised as its file name, e.g.
/// `"tip_frontal"` or `"unknown"`).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum EventKind {
    /// One of the four index modes.
    Mode(Mode),
    /// An MII whose kind the observer could not tell.
    Unknown,
}

impl EventKind {
    /// The name used in files (`tip_frontal`, ..., `unknown`).
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Mode(m) => m.name(),
            EventKind::Unknown => "unknown",
        }
    }

    /// Parse a file name; only the four index modes and `unknown`.
    pub fn parse(s: &str) -> Option<EventKind> {
        if s == "unknown" {
            return Some(EventKind::Unknown);
        }
        INDEX_MODES
            .into_iter()
            .find(|m| m.name() == s)
            .map(EventKind::Mode)
    }

    /// The kinds, in table order: the four modes, then `unknown`.
    pub const ALL: [EventKind; 5] = [
        EventKind::Mode(Mode::Slide),
        EventKind::Mode(Mode::TipFrontal),
        EventKind::Mode(Mode::TipSagittal),
        EventKind::Mode(Mode::Yaw),
        EventKind::Unknown,
    ];

    /// 0..4 for the modes in [`INDEX_MODES`] order, 4 for unknown.
    pub(crate) fn slot(self) -> usize {
        match self {
            EventKind::Mode(m) => index_mode_position(m).unwrap_or(4),
            EventKind::Unknown => 4,
        }
    }
}

impl Serialize for EventKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl fmt::Display for EventKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One logged event.
#[derive(Clone, Debug, PartialEq)]
pub struct ObservedEvent {
    /// Time, s.
    pub t: f64,
    /// Station name.
    pub station: String,
    /// What was logged.
    pub kind: EventKind,
    /// 1-based line in its file (0 when not read from a file), for errors.
    pub line: usize,
}

fn field_err(path: &str, line: usize, column: &str, message: String) -> Error {
    Error::CsvField {
        path: path.to_string(),
        line,
        column: column.to_string(),
        message,
    }
}

/// Parse an events CSV held in `text`; `path` labels errors.
pub fn parse_events(text: &str, path: &str) -> Result<Vec<ObservedEvent>> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((hl, header)) = lines.next() else {
        return Err(field_err(
            path,
            1,
            "header",
            format!(
                "empty events file; expected the header `{EVENTS_HEADER}` (a log with no event is the header alone)"
            ),
        ));
    };
    let h: Vec<&str> = header.split(',').map(str::trim).collect();
    if h.join(",") != EVENTS_HEADER {
        return Err(field_err(
            path,
            hl,
            "header",
            format!("`{header}`; expected exactly `{EVENTS_HEADER}`"),
        ));
    }
    let mut out: Vec<ObservedEvent> = Vec::new();
    for (ln, line) in lines {
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        if f.len() != 3 {
            return Err(field_err(
                path,
                ln,
                "line",
                format!("{} fields; expected 3 ({EVENTS_HEADER})", f.len()),
            ));
        }
        let t: f64 = f[0]
            .parse()
            .map_err(|_| field_err(path, ln, "t", format!("`{}` is not a number (s)", f[0])))?;
        if !t.is_finite() {
            return Err(field_err(path, ln, "t", format!("{t} is not finite")));
        }
        if let Some(prev) = out.last()
            && t < prev.t
        {
            return Err(field_err(
                path,
                ln,
                "t",
                format!(
                    "events are not sorted by time: {t} s after {} s on line {}; sort the log by t",
                    prev.t, prev.line
                ),
            ));
        }
        if f[1].is_empty() {
            return Err(field_err(path, ln, "station", "empty station name".into()));
        }
        let kind = EventKind::parse(f[2]).ok_or_else(|| {
            field_err(
                path,
                ln,
                "kind",
                format!(
                    "unknown kind `{}`; expected one of {}",
                    f[2],
                    EventKind::ALL.map(EventKind::name).join(", ")
                ),
            )
        })?;
        out.push(ObservedEvent {
            t,
            station: f[1].to_string(),
            kind,
            line: ln,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_a_log_and_an_empty_one() {
        let ev = parse_events(
            "t,station,kind\n1.5,bridge,tip_frontal\n\n2.0,aft,unknown\n2.0,bridge,slide\n",
            "e.csv",
        )
        .unwrap();
        assert_eq!(ev.len(), 3);
        assert_eq!(ev[0].kind, EventKind::Mode(Mode::TipFrontal));
        assert_eq!(ev[1].kind, EventKind::Unknown);
        assert_eq!(ev[2].line, 5);
        assert!(
            parse_events("t,station,kind\n", "e.csv")
                .unwrap()
                .is_empty()
        );
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let cases = [
            ("", "e.csv:1: header"),
            ("t,kind,station\n", "e.csv:1: header"),
            ("t,station,kind\n1,bridge\n", "e.csv:2: line"),
            ("t,station,kind\nx,bridge,slide\n", "e.csv:2: t"),
            ("t,station,kind\ninf,bridge,slide\n", "e.csv:2: t"),
            ("t,station,kind\n1,bridge,fall\n", "e.csv:2: kind"),
            ("t,station,kind\n1,,slide\n", "e.csv:2: station"),
            (
                "t,station,kind\n3,bridge,slide\n2,bridge,slide\n",
                "e.csv:3: t",
            ),
        ];
        for (text, want) in cases {
            let e = parse_events(text, "e.csv").unwrap_err().to_string();
            assert!(e.starts_with(want), "{text:?}: {e}");
        }
        let e = parse_events("t,station,kind\n3,b,slide\n2,b,slide\n", "e.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("not sorted") && e.contains("line 2"), "{e}");
        let e = parse_events("t,station,kind\n1,b,fall\n", "e.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unknown kind `fall`") && e.contains("tip_sagittal"),
            "{e}"
        );
    }
}
