//! `envelope.csv` and the "limiting Hs against Tp" plots of a study whose
//! seaway is a scatter diagram: per case, speed and heading, the limiting
//! Hs over the cells of each peak period alone (on the worst ratio,
//! interpolated between the cells' Hs and never extrapolated), so the
//! operability envelope shows which periods limit.

use super::*;

/// Cases whose envelope is kept for plots (the CSV holds every case).
pub(crate) const ENVELOPE_PLOT_CASES: usize = 64;

/// The schema of `envelope.csv`: the keys of `operability.csv`, the peak
/// period, its limiting Hs (empty unless within the cells of that period),
/// the status of that value and the criterion limiting there.
pub(crate) fn envelope_schema(study: &Study) -> Result<TableSchema> {
    use ColumnKind::*;
    let mut cols = vec![
        ColumnSpec::new("station", Str),
        ColumnSpec::new("person", Str),
        ColumnSpec::new("footprint", Str),
    ];
    if study.loads_given {
        cols.push(ColumnSpec::new("load", Str));
    }
    cols.extend([
        ColumnSpec::new("speed_kn", F64),
        ColumnSpec::new("heading_deg", F64),
        ColumnSpec::new("tp_s", F64),
        ColumnSpec::nullable("limiting_hs_m", F64),
        ColumnSpec::nullable("limiting_hs_status", Str),
        ColumnSpec::nullable("limiting_criterion", Str),
    ]);
    Ok(TableSchema::new(cols)?)
}

/// The envelope of one case kept for plots: per (speed, heading, Tp) the
/// value drawn ([`plot_hs`]).
#[derive(Clone, Debug)]
pub(crate) struct EnvelopeCase {
    /// Position in the folded groups' sorted keys.
    pub(crate) case: usize,
    /// `cells[(speed * n_headings + heading) * n_tp + tp]`.
    pub(crate) cells: Vec<Option<f64>>,
}

/// `envelope.csv` as it is written, with the head of it for the report and
/// the cases kept for plots.
pub(crate) struct EnvelopeWriter {
    csv: CsvAppender,
    head: TableBuilder,
    pub(crate) plot_cases: Vec<EnvelopeCase>,
    n_headings: usize,
    n_speeds: usize,
    n_tp: usize,
}

/// What the envelope leaves for the report and plots.
pub(crate) struct EnvelopeOut {
    /// The envelope's peak periods, s.
    pub(crate) tps: Vec<f64>,
    /// Its first [`REPORT_ROWS`] rows.
    pub(crate) head: Table,
    /// Its number of rows.
    pub(crate) rows: usize,
    /// The cases kept for plots.
    pub(crate) plot_cases: Vec<EnvelopeCase>,
}

impl EnvelopeWriter {
    /// Starts `envelope.csv` at `path`; `None` when the study has no
    /// envelope ([`tp_grid`] empty).
    pub(crate) fn create(study: &Study, n_tp: usize, path: &Path) -> Result<Option<Self>> {
        if n_tp == 0 {
            return Ok(None);
        }
        let schema = envelope_schema(study)?;
        Ok(Some(Self {
            csv: CsvAppender::create(path, schema.clone())?,
            head: TableBuilder::new(schema),
            plot_cases: vec![],
            n_headings: study.headings.len(),
            n_speeds: study.speeds.len(),
            n_tp,
        }))
    }

    /// Appends the rows of group `g` of case `p` at (`speed`, `heading`);
    /// `keys` the row's key values (station ... heading), `tps` the periods.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn push(
        &mut self,
        study: &Study,
        p: usize,
        speed: usize,
        heading: usize,
        keys: &[Value<'_>],
        tps: &[f64],
        g: &GroupRow,
    ) -> Result<()> {
        let keep = match self.plot_cases.last() {
            Some(c) if c.case == p => true,
            _ if self.plot_cases.len() < ENVELOPE_PLOT_CASES => {
                self.plot_cases.push(EnvelopeCase {
                    case: p,
                    cells: vec![None; self.n_speeds * self.n_headings * self.n_tp],
                });
                true
            }
            _ => false,
        };
        for (i, (t, &tp)) in g.per_tp.iter().zip(tps).enumerate() {
            let mut row = keys.to_vec();
            row.extend([
                Value::F64(tp),
                opt(finite_hs(t.limit)),
                t.limit
                    .as_ref()
                    .map_or(Value::Null, |l| Value::Str(hs_status(l))),
                t.criterion.map_or(Value::Null, |c| {
                    Value::Str(&study.criteria.criteria[c as usize].name)
                }),
            ]);
            self.csv.append_row(&row)?;
            if self.head.n_rows() < REPORT_ROWS {
                self.head.push_row(&row)?;
            }
            if keep && let Some(c) = self.plot_cases.last_mut() {
                c.cells[(speed * self.n_headings + heading) * self.n_tp + i] = plot_hs(t.limit);
            }
        }
        Ok(())
    }

    /// Closes the file.
    pub(crate) fn finish(self, tps: Vec<f64>) -> Result<EnvelopeOut> {
        let rows = usize::try_from(self.csv.finish()?).unwrap_or(usize::MAX);
        Ok(EnvelopeOut {
            tps,
            head: self.head.finish(),
            rows,
            plot_cases: self.plot_cases,
        })
    }
}

/// The envelope plot of case `c` at speed `speed`: limiting Hs against Tp,
/// one line per heading (the headings with at least two drawn periods);
/// `None` when no heading has.
pub(crate) fn envelope_plot(
    study: &Study,
    keys: &[CaseKey],
    env: &EnvelopeOut,
    c: &EnvelopeCase,
    speed: usize,
) -> Result<Option<XyPlot>> {
    let (nh, nt) = (study.headings.len(), env.tps.len());
    let lines: Vec<XyLine> = (0..nh)
        .filter_map(|h| {
            let points: Vec<(f64, f64)> = (0..nt)
                .filter_map(|i| c.cells[(speed * nh + h) * nt + i].map(|v| (env.tps[i], v)))
                .collect();
            (points.len() >= 2).then(|| XyLine {
                name: format!(
                    "heading {} deg",
                    reports::render::format_number(study.headings_deg[h], 4)
                ),
                points,
            })
        })
        .collect();
    if lines.is_empty() {
        return Ok(None);
    }
    let k = keys[c.case];
    let label = CaseLabel::of(study, &k, true);
    Ok(Some(XyPlot::new(
        format!(
            "{}{}: limiting Hs against Tp at {} kn",
            study.stations[k.station].name,
            label.title,
            reports::render::format_number(study.speeds_kn[speed], 4)
        ),
        "peak period Tp (s)",
        "limiting Hs (m)",
        lines,
        vec![],
        vec![],
    )?))
}

/// Draws the envelope plots (PNG and SVG in `dir`) of the cases kept, per
/// speed; returns (caption, SVG file) for the report.
pub(crate) fn draw_envelopes(
    study: &Study,
    keys: &[CaseKey],
    env: &EnvelopeOut,
    dir: &Path,
) -> Result<Vec<(String, PathBuf)>> {
    use rayon::prelude::*;
    std::fs::create_dir_all(dir).map_err(|source| Error::io(dir, source))?;
    let jobs: Vec<(&EnvelopeCase, usize)> = env
        .plot_cases
        .iter()
        .flat_map(|c| (0..study.speeds.len()).map(move |v| (c, v)))
        .collect();
    let drawn: Vec<Result<Option<(String, PathBuf)>>> = jobs
        .into_par_iter()
        .map(|(c, speed)| {
            let Some(plot) = envelope_plot(study, keys, env, c, speed)? else {
                return Ok(None);
            };
            let k = keys[c.case];
            let first = c.case == 0 || keys[c.case - 1].station != k.station;
            let label = CaseLabel::of(study, &k, first);
            let stem = dir.join(format!(
                "{}{}__envelope_{}kn",
                study.stations[k.station].name,
                label.stem,
                reports::render::format_number(study.speeds_kn[speed], 4)
            ));
            plot.write_png_and_svg_with(&stem, reports::Durability::Staged)?;
            let mut svg = stem.into_os_string();
            svg.push(".svg");
            Ok(Some((
                format!(
                    "{} (a period whose cells all pass is drawn at their highest Hs, one \
                     failing from its calmest cell at 0; envelope.csv gives the status)",
                    plot_title(&plot)
                ),
                PathBuf::from(svg),
            )))
        })
        .collect();
    let mut out = vec![];
    for d in drawn {
        out.extend(d?);
    }
    Ok(out)
}

/// An envelope plot's title.
fn plot_title(plot: &XyPlot) -> String {
    plot.title().to_string()
}
