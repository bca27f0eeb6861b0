//! The error type of the `criteria` crate.
//!
//! Vertex and edge numbers in footprint messages are 0-based positions in the
//! list the user gave; edge `i` runs from vertex `i` to vertex `i + 1` (the
//! last edge closes the polygon back to vertex 0).

/// Everything that can go wrong in `criteria`.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Any invalid input, described.
    #[error("{0}")]
    Invalid(String),

    /// A numeric parameter outside its allowed range.
    #[error("{name} = {value}: expected {expected}")]
    Parameter {
        /// Parameter name (as in the configuration where it has one).
        name: String,
        /// The offending value.
        value: f64,
        /// What was expected, e.g. "a positive finite number".
        expected: &'static str,
    },

    /// A footprint polygon with fewer than three vertices.
    #[error("footprint has {count} vertices: a polygon needs at least 3")]
    FootprintTooFewVertices {
        /// Number of vertices given.
        count: usize,
    },

    /// A footprint vertex with a NaN or infinite coordinate.
    #[error("footprint vertex {vertex} = ({x}, {y}) is not finite")]
    FootprintNonFinite {
        /// 0-based vertex index.
        vertex: usize,
        /// Its x coordinate (m, MO from A).
        x: f64,
        /// Its y coordinate (m, MO from A).
        y: f64,
    },

    /// Two footprint vertices at the same place.
    #[error(
        "footprint vertices {first} and {second} coincide at ({x}, {y}): remove the duplicate \
         (do not repeat the first vertex at the end either; the polygon closes itself)"
    )]
    FootprintDuplicateVertex {
        /// 0-based index of the first vertex.
        first: usize,
        /// 0-based index of the second vertex.
        second: usize,
        /// Shared x coordinate (m).
        x: f64,
        /// Shared y coordinate (m).
        y: f64,
    },

    /// Two footprint edges cross or overlap (the polygon is not simple).
    #[error(
        "footprint is self-intersecting: edge {edge_a} (vertex {a0} -> {a1}) and edge {edge_b} \
         (vertex {b0} -> {b1}) {how} near ({x}, {y})"
    )]
    FootprintSelfIntersection {
        /// 0-based index of the first edge.
        edge_a: usize,
        /// Its start vertex.
        a0: usize,
        /// Its end vertex.
        a1: usize,
        /// 0-based index of the second edge.
        edge_b: usize,
        /// Its start vertex.
        b0: usize,
        /// Its end vertex.
        b1: usize,
        /// "cross", "touch" or "overlap".
        how: &'static str,
        /// x of (one point of) the intersection (m).
        x: f64,
        /// y of (one point of) the intersection (m).
        y: f64,
    },

    /// A footprint whose coordinates are so large (or so small) that its area
    /// cannot be computed in floating point.
    #[error(
        "footprint vertices reach {size:e} m from the station point A: the area (of order {size:e}^2 \
         m^2) {how} in floating point; vertices are metres relative to A (a stance is about 0.3 m \
         across)"
    )]
    FootprintOutOfRange {
        /// Largest coordinate magnitude (m).
        size: f64,
        /// "overflows" or "underflows".
        how: &'static str,
    },

    /// A footprint with (numerically) zero area, e.g. all vertices collinear.
    #[error(
        "footprint is degenerate: its area is {area} m^2 (all vertices collinear or too close \
         together); a stance needs a non-zero area"
    )]
    FootprintDegenerate {
        /// Enclosed area (m^2).
        area: f64,
    },

    /// The station point A (the origin of the footprint coordinates) is not
    /// strictly inside the polygon.
    #[error(
        "footprint does not contain the station point A = (0, 0) strictly inside (signed margin \
         {margin} m); vertices are MO coordinates relative to A, not absolute positions"
    )]
    FootprintOriginOutside {
        /// Signed margin of the origin (m, positive inside).
        margin: f64,
    },

    /// The footprint is valid by our checks but `geo` rejects it.
    #[error("footprint is not a valid polygon: {0}")]
    FootprintInvalid(String),

    /// An operation that needs a convex footprint got a non-convex one.
    #[error("footprint is not convex: {0}")]
    FootprintNotConvex(String),

    /// A sample with a NaN or infinite value.
    #[error("sample {index} (t = {t}): {field} is not finite ({value})")]
    NonFiniteSample {
        /// 0-based sample index.
        index: usize,
        /// Sample time (s).
        t: f64,
        /// Which field.
        field: &'static str,
        /// Its value.
        value: f64,
    },

    /// Sample times that do not increase strictly.
    #[error(
        "sample {index}: time {t} s does not follow the previous {previous} s (times must increase strictly)"
    )]
    TimeNotIncreasing {
        /// 0-based sample index.
        index: usize,
        /// The previous time (s).
        previous: f64,
        /// This time (s).
        t: f64,
    },

    /// An unknown built-in criteria set.
    #[error("unknown criteria set \"{name}\"; built-in sets: {known}")]
    UnknownCriteriaSet {
        /// The name asked for.
        name: String,
        /// Comma-separated list of known names.
        known: String,
    },

    /// A criteria file that is not valid TOML or does not match the schema.
    #[error("{origin}: {message}")]
    CriteriaParse {
        /// File name (or `builtin:NAME`).
        origin: String,
        /// The parser's message (with line and column).
        message: String,
    },

    /// A field of a criterion with a wrong value.
    #[error("{origin}: {field}: {message}")]
    CriteriaField {
        /// File name (or `builtin:NAME`, or `study`).
        origin: String,
        /// Field path, e.g. `criteria[3].unit`.
        field: String,
        /// What is wrong and what was expected.
        message: String,
    },

    /// A file that could not be read.
    #[error("{path}: {message}")]
    Io {
        /// File path.
        path: String,
        /// The operating system's message.
        message: String,
    },

    /// Operability input that does not fit together.
    #[error("operability: {0}")]
    Operability(String),

    /// A malformed line or field of a CSV input (trial event logs): names
    /// the file, the 1-based line and the column.
    #[error("{path}:{line}: {column}: {message}")]
    CsvField {
        /// File path (or a label).
        path: String,
        /// 1-based line number.
        line: usize,
        /// Column name (`t`, `station`, `kind`, or `header`/`line` for the
        /// whole line).
        column: String,
        /// What is wrong and what was expected.
        message: String,
    },

    /// Calibration input that does not fit together (names the run and
    /// station).
    #[error("calibration: {0}")]
    Calibration(String),
}

/// Result alias of the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// `Ok(v)` when `v` is finite and `> 0`, else a [`Error::Parameter`] naming it.
pub(crate) fn positive(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::Parameter {
            name: name.to_string(),
            value,
            expected: "a positive finite number",
        })
    }
}

/// `Ok(v)` when `v` is finite and `>= 0`, else a [`Error::Parameter`] naming it.
pub(crate) fn non_negative(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::Parameter {
            name: name.to_string(),
            value,
            expected: "a non-negative finite number",
        })
    }
}

/// `Ok(v)` when `v` is finite, else a [`Error::Parameter`] naming it.
pub(crate) fn finite(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::Parameter {
            name: name.to_string(),
            value,
            expected: "a finite number",
        })
    }
}
