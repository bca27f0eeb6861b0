//! `modelDescription.xml` for FMI 2.0 and 3.0 co-simulation.

use super::{Experiment, FmiVersion};
use crate::cosim::{Causality, Unit, Variable};
use std::fmt::Write;

/// Escape text for an XML attribute.
fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o
}

/// A float as XML text that reads back to the same value.
fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:?}")
    } else if v > 0.0 {
        "INF".into()
    } else if v < 0.0 {
        "-INF".into()
    } else {
        "NaN".into()
    }
}

/// SI base-unit exponents (kg, m, s, rad) and factor of a unit symbol.
fn base_unit(u: &str) -> Option<([i32; 4], f64)> {
    Some(match u {
        "s" => ([0, 0, 1, 0], 1.0),
        "m" => ([0, 1, 0, 0], 1.0),
        "m/s" => ([0, 1, -1, 0], 1.0),
        "m/s2" => ([0, 1, -2, 0], 1.0),
        "rad" => ([0, 0, 0, 1], 1.0),
        "rad/s" => ([0, 0, -1, 1], 1.0),
        "rad/s2" => ([0, 0, -2, 1], 1.0),
        "deg" => ([0, 0, 0, 1], std::f64::consts::PI / 180.0),
        "kn" => ([0, 1, -1, 0], 1852.0 / 3600.0),
        "kg" => ([1, 0, 0, 0], 1.0),
        "kg.m2" => ([1, 2, 0, 0], 1.0),
        "N" => ([1, 1, -2, 0], 1.0),
        "N.m" => ([1, 2, -2, 0], 1.0),
        "N/m" => ([1, 0, -2, 0], 1.0),
        "N.s/m" => ([1, 0, -1, 0], 1.0),
        _ => return None,
    })
}

fn unit_definitions(vars: &[Variable]) -> String {
    let mut units: Vec<&str> = vars
        .iter()
        .map(|v| v.unit)
        .filter(|u| base_unit(u).is_some())
        .collect();
    units.sort_unstable();
    units.dedup();
    let mut o = String::from("  <UnitDefinitions>\n");
    for u in units {
        let (e, f) = base_unit(u).unwrap_or(([0; 4], 1.0));
        let mut attrs = String::new();
        for (name, x) in ["kg", "m", "s", "rad"].iter().zip(e) {
            if x != 0 {
                let _ = write!(attrs, " {name}=\"{x}\"");
            }
        }
        if (f - 1.0).abs() > 0.0 {
            let _ = write!(attrs, " factor=\"{}\"", num(f));
        }
        let _ = writeln!(
            o,
            "    <Unit name=\"{}\">\n      <BaseUnit{attrs}/>\n    </Unit>",
            esc(u)
        );
    }
    o.push_str("  </UnitDefinitions>\n");
    o
}

/// The model description of `unit` as an FMU of `version` with the model
/// identifier `id`, default experiment `exp` and instantiation token/GUID
/// `token`.
pub fn model_description(
    unit: &Unit,
    version: FmiVersion,
    id: &str,
    exp: &Experiment,
    token: &str,
) -> String {
    let vars = unit.variables();
    let kind = unit.kind();
    let mut o = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let description = esc(kind.description());
    let tool = format!("mii {}", env!("CARGO_PKG_VERSION"));
    let has_unit = |v: &Variable| base_unit(v.unit).is_some();
    match version {
        FmiVersion::V3 => {
            let _ = writeln!(
                o,
                "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{id}\" description=\"{description}\" \
                 instantiationToken=\"{token}\" generationTool=\"{tool}\" variableNamingConvention=\"flat\">"
            );
            let _ = writeln!(
                o,
                "  <CoSimulation modelIdentifier=\"{id}\" canHandleVariableCommunicationStepSize=\"true\" \
                 canGetAndSetFMUState=\"false\" canSerializeFMUState=\"false\" \
                 providesIntermediateUpdate=\"false\" hasEventMode=\"false\"/>"
            );
            o.push_str(&unit_definitions(vars));
            let _ = writeln!(
                o,
                "  <DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>",
                num(exp.start),
                num(exp.stop),
                num(exp.step)
            );
            o.push_str("  <ModelVariables>\n");
            for v in vars {
                let mut a = format!(
                    "name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"",
                    esc(&v.name),
                    v.vr,
                    esc(&v.description),
                    v.causality.fmi_name(),
                    v.variability.fmi_name()
                );
                if v.causality == Causality::CalculatedParameter {
                    a.push_str(" initial=\"calculated\"");
                }
                if has_unit(v) {
                    let _ = write!(a, " unit=\"{}\"", esc(v.unit));
                }
                if let Some(s) = v.start {
                    let _ = write!(a, " start=\"{}\"", num(s));
                }
                let _ = writeln!(o, "    <Float64 {a}/>");
            }
            o.push_str("  </ModelVariables>\n  <ModelStructure>\n");
            for v in vars.iter().filter(|v| v.causality == Causality::Output) {
                let _ = writeln!(o, "    <Output valueReference=\"{}\"/>", v.vr);
            }
            for v in vars.iter().filter(|v| {
                matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter
                )
            }) {
                let _ = writeln!(o, "    <InitialUnknown valueReference=\"{}\"/>", v.vr);
            }
            o.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
        }
        FmiVersion::V2 => {
            let _ = writeln!(
                o,
                "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{id}\" description=\"{description}\" \
                 guid=\"{token}\" generationTool=\"{tool}\" variableNamingConvention=\"flat\" \
                 numberOfEventIndicators=\"0\">"
            );
            let _ = writeln!(
                o,
                "  <CoSimulation modelIdentifier=\"{id}\" canHandleVariableCommunicationStepSize=\"true\" \
                 canInterpolateInputs=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" \
                 canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"false\" \
                 canSerializeFMUstate=\"false\"/>"
            );
            o.push_str(&unit_definitions(vars));
            let _ = writeln!(
                o,
                "  <DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>",
                num(exp.start),
                num(exp.stop),
                num(exp.step)
            );
            // FMI 2.0 makes the independent variable optional, and some
            // importers (FMI Library) want a start value on it that the
            // standard forbids: leave it out. Indices are 1-based over the
            // variables listed.
            let listed: Vec<&Variable> = vars
                .iter()
                .filter(|v| v.causality != Causality::Independent)
                .collect();
            o.push_str("  <ModelVariables>\n");
            for (i, v) in listed.iter().enumerate() {
                let _ = writeln!(o, "    <!-- index {} -->", i + 1);
                let mut a = format!(
                    "name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"",
                    esc(&v.name),
                    v.vr,
                    esc(&v.description),
                    v.causality.fmi_name(),
                    v.variability.fmi_name()
                );
                if v.causality == Causality::CalculatedParameter {
                    a.push_str(" initial=\"calculated\"");
                }
                let mut r = String::new();
                if has_unit(v) {
                    let _ = write!(r, " unit=\"{}\"", esc(v.unit));
                }
                if let Some(s) = v.start {
                    let _ = write!(r, " start=\"{}\"", num(s));
                }
                let _ = writeln!(
                    o,
                    "    <ScalarVariable {a}>\n      <Real{r}/>\n    </ScalarVariable>"
                );
            }
            o.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
            for (i, v) in listed.iter().enumerate() {
                if v.causality == Causality::Output {
                    let _ = writeln!(o, "      <Unknown index=\"{}\"/>", i + 1);
                }
            }
            o.push_str("    </Outputs>\n    <InitialUnknowns>\n");
            for (i, v) in listed.iter().enumerate() {
                if matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter
                ) {
                    let _ = writeln!(o, "      <Unknown index=\"{}\"/>", i + 1);
                }
            }
            o.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_and_text_is_escaped() {
        for v in [0.1, 1e-300, -2.5, 6.44, 1.0 / 3.0] {
            let back: f64 = num(v).parse().unwrap();
            assert_eq!(back.to_bits(), v.to_bits());
        }
        assert_eq!(num(f64::INFINITY), "INF");
        assert_eq!(esc("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }

    #[test]
    fn derived_units_are_si() {
        // N = kg m s^-2; a knot is 1852 m per hour.
        assert_eq!(base_unit("N").unwrap().0, [1, 1, -2, 0]);
        let (e, f) = base_unit("kn").unwrap();
        assert_eq!(e, [0, 1, -1, 0]);
        assert!((f - 0.514_444_444).abs() < 1e-9);
        assert!((base_unit("deg").unwrap().1 - 0.017_453_292_519_943_295).abs() < 1e-15);
    }
}
