//! `operability.csv`: per case, speed and heading, streamed from the folded
//! groups, with each case's operability index; and `limiting.csv`: the
//! same rows once per criterion that applies, with its own limiting Hs and
//! largest ratio.

use super::*;

/// What `operability.csv` leaves for the other outputs.
pub(crate) struct OperabilityOut {
    /// Its first [`REPORT_ROWS`] rows.
    pub(crate) head: Table,
    /// Its number of rows.
    pub(crate) rows: usize,
    /// The operability index of each case (sorted keys), `None` when a
    /// group of the case has no evaluated sea state.
    pub(crate) index: Vec<Option<f64>>,
    /// The criteria of the first group (the polars per criterion), sorted by name.
    pub(crate) criteria: Vec<u16>,
    /// Percent time operable per case and speed (rows) and heading
    /// (columns), the first [`REPORT_ROWS`] rows.
    pub(crate) pto: Table,
    /// `envelope.csv`, when the seaway is a scatter diagram.
    pub(crate) envelope: Option<EnvelopeOut>,
}

/// The schema of the percent-time-operable table: the case's keys, the
/// speed, then one column per heading.
fn pto_schema(study: &Study) -> Result<TableSchema> {
    use ColumnKind::*;
    let mut cols = vec![
        ColumnSpec::new("station", Str),
        ColumnSpec::new("person", Str),
        ColumnSpec::new("footprint", Str),
    ];
    if study.loads_given {
        cols.push(ColumnSpec::new("load", Str));
    }
    cols.push(ColumnSpec::new("speed_kn", F64));
    for h in &study.headings_deg {
        cols.push(ColumnSpec::nullable(
            format!(
                "pto_percent_at_{}_deg",
                reports::render::format_number(*h, 4)
            ),
            F64,
        ));
    }
    Ok(TableSchema::new(cols)?)
}

/// The schema of `operability.csv` (a `load` column when the study lists loads).
pub(crate) fn operability_schema(study: &Study) -> Result<TableSchema> {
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
        ColumnSpec::nullable("limiting_sea_state", Str),
        ColumnSpec::nullable("limiting_sea_state_hs_m", F64),
        ColumnSpec::nullable("limiting_criterion", Str),
        ColumnSpec::nullable("limiting_hs_m", F64),
        ColumnSpec::nullable("limiting_hs_status", Str),
        ColumnSpec::new("all_sea_states_pass", Bool),
        ColumnSpec::nullable("pto_percent", F64),
    ]);
    Ok(TableSchema::new(cols)?)
}

/// The schema of `limiting.csv`: the keys of `operability.csv`, then per
/// criterion its limiting Hs (m, empty unless within the studied sea
/// states), the status of that value, and its largest ratio over the sea
/// states.
pub(crate) fn limiting_schema(study: &Study) -> Result<TableSchema> {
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
        ColumnSpec::new("criterion", Str),
        ColumnSpec::nullable("limiting_hs_m", F64),
        ColumnSpec::nullable("limiting_hs_status", Str),
        ColumnSpec::new("max_ratio", F64),
    ]);
    Ok(TableSchema::new(cols)?)
}

/// Streams `operability.csv` from the folded groups, sorted by case
/// (station, person, footprint, ...), speed and heading, and computes each
/// case's operability index on the way.
pub(crate) fn write_operability(
    study: &Study,
    groups: &mut FoldedGroups,
    path: &Path,
) -> Result<OperabilityOut> {
    let speed_w = Weights::new(&study.speed_weights, "speed weights")?;
    let heading_w = Weights::new(&study.heading_weights, "heading weights")?;
    let schema = operability_schema(study)?;
    let mut csv = CsvAppender::create(path, schema.clone())?;
    let limiting_path = path.with_file_name("limiting.csv");
    let mut per_csv = CsvAppender::create(&limiting_path, limiting_schema(study)?)?;
    // The criteria in name order, for the rows of limiting.csv.
    let mut by_name: Vec<usize> = (0..study.criteria.criteria.len()).collect();
    by_name.sort_by(|&a, &b| {
        study.criteria.criteria[a]
            .name
            .cmp(&study.criteria.criteria[b].name)
    });
    let mut head = TableBuilder::new(schema);
    let mut pto = TableBuilder::new(pto_schema(study)?);
    let tps = groups.tps.clone();
    let mut envelope =
        EnvelopeWriter::create(study, tps.len(), &path.with_file_name("envelope.csv"))?;
    let mut index = Vec::with_capacity(groups.keys.len());
    let mut first_criteria: Option<Vec<u16>> = None;
    let (nv, nh) = (study.speeds.len(), study.headings.len());
    let chunk = groups.chunk();
    let mut rows = CaseRows {
        first: 0,
        n: 0,
        record: 0,
        buf: Vec::new(),
    };
    let mut first = 0;
    while first < groups.keys.len() {
        let n = chunk.min(groups.keys.len() - first);
        groups.read(first, n, &mut rows)?;
        for p in first..first + n {
            let k = groups.keys[p];
            let mut grid = vec![vec![0.0; nh]; nv];
            let mut complete = true;
            for (speed, grid_row) in grid.iter_mut().enumerate() {
                let mut pto_row: Vec<Value<'_>> = vec![
                    Value::Str(&study.stations[k.station].name),
                    Value::Str(&study.persons[k.person].name),
                    Value::Str(&study.footprints[k.footprint].name),
                ];
                if study.loads_given {
                    pto_row.push(Value::Str(&study.loads[k.load].name));
                }
                pto_row.push(Value::F64(study.speeds_kn[speed]));
                for (heading, cell) in grid_row.iter_mut().enumerate() {
                    let Some(g) = groups.row(&rows, p, speed, heading) else {
                        pto_row.push(Value::Null);
                        continue;
                    };
                    pto_row.push(opt(g.pto));
                    if first_criteria.is_none() {
                        let mut names: Vec<u16> = (0..g.per_criterion.len())
                            .filter(|&i| g.per_criterion[i].is_some())
                            .map(|i| i as u16)
                            .collect();
                        names.sort_by(|a, b| {
                            let name = |i: &u16| &study.criteria.criteria[*i as usize].name;
                            name(a).cmp(name(b))
                        });
                        first_criteria = Some(names);
                    }
                    let mut row = vec![
                        Value::Str(&study.stations[k.station].name),
                        Value::Str(&study.persons[k.person].name),
                        Value::Str(&study.footprints[k.footprint].name),
                    ];
                    if study.loads_given {
                        row.push(Value::Str(&study.loads[k.load].name));
                    }
                    row.extend([
                        Value::F64(study.speeds_kn[speed]),
                        Value::F64(study.headings_deg[heading]),
                        g.limiting.map_or(Value::Null, |i| {
                            Value::Str(&study.conditions[i as usize].label)
                        }),
                        opt(g.limiting_hs),
                        g.criterion.map_or(Value::Null, |i| {
                            Value::Str(&study.criteria.criteria[i as usize].name)
                        }),
                        opt(finite_hs(g.hs_limit)),
                        g.hs_limit
                            .as_ref()
                            .map_or(Value::Null, |l| Value::Str(hs_status(l))),
                        Value::Bool(g.all_pass),
                        opt(g.pto),
                    ]);
                    csv.append_row(&row)?;
                    let keys = if study.loads_given { 6 } else { 5 };
                    if let Some(e) = envelope.as_mut() {
                        e.push(study, p, speed, heading, &row[..keys], &tps, &g)?;
                    }
                    for &ci in &by_name {
                        let Some(c) = g.per_criterion[ci] else {
                            continue;
                        };
                        let mut r = row[..keys].to_vec();
                        r.extend([
                            Value::Str(&study.criteria.criteria[ci].name),
                            opt(finite_hs(c.limit)),
                            c.limit
                                .as_ref()
                                .map_or(Value::Null, |l| Value::Str(hs_status(l))),
                            Value::F64(c.max_ratio),
                        ]);
                        per_csv.append_row(&r)?;
                    }
                    if head.n_rows() < REPORT_ROWS {
                        head.push_row(&row)?;
                    }
                    match g.pto {
                        Some(v) => *cell = v,
                        None => complete = false,
                    }
                }
                if pto.n_rows() < REPORT_ROWS {
                    pto.push_row(&pto_row)?;
                }
            }
            index.push(if complete {
                Some(operability_index(&grid, Some(&speed_w), Some(&heading_w))?)
            } else {
                None
            });
        }
        first += n;
    }
    let rows = usize::try_from(csv.finish()?).unwrap_or(usize::MAX);
    per_csv.finish()?;
    Ok(OperabilityOut {
        head: head.finish(),
        rows,
        index,
        criteria: first_criteria.unwrap_or_default(),
        pto: pto.finish(),
        envelope: envelope.map(|e| e.finish(tps)).transpose()?,
    })
}
