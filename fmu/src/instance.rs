//! One FMU instance in safe Rust: a [`Unit`] built from the FMU's resources,
//! the FMI state machine, and messages to the importer's logger. The C entry
//! points in [`crate::ffi`] only convert pointers and call this.

use mii::cosim::{Unit, UnitKind};
use mii::fmi::{CASE_FILE, UNIT_FILE, token};
use std::path::{Path, PathBuf};

/// FMI status codes (the same numbers in FMI 2.0 and 3.0).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
#[repr(i32)]
pub enum Status {
    /// All well.
    Ok = 0,
    /// Something to note; the call succeeded.
    Warning = 1,
    /// The call could not be carried out; the instance can go on.
    Discard = 2,
    /// The call failed; the instance must be reset or freed.
    Error = 3,
    /// The instance is unusable.
    Fatal = 4,
}

/// The importer's logger: (status, category, message).
pub type Logger = Box<dyn Fn(Status, &str, &str)>;

#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Phase {
    Instantiated,
    Initialization,
    Step,
    Terminated,
}

/// One instance of a unit.
pub struct Instance {
    name: String,
    kind: UnitKind,
    text: String,
    case_path: PathBuf,
    unit: Unit,
    /// Parameters set so far, replayed when the unit is rebuilt.
    parameters: Vec<(u32, f64)>,
    /// Inputs set before step mode, replayed when the unit is rebuilt (only
    /// those: an input never set keeps its start value and, for the deck
    /// time stamps, stays unchecked).
    inputs: Vec<(u32, f64)>,
    /// True when a parameter changed after the unit was initialized early
    /// (outputs read in initialization mode).
    stale: bool,
    logger: Logger,
    logging: bool,
    phase: Phase,
    start: f64,
}

/// The resource folder of an FMI 2.0 resource location (a `file:` URI).
pub fn resources_from_uri(uri: &str) -> Option<PathBuf> {
    let rest = uri
        .strip_prefix("file://localhost")
        .or_else(|| uri.strip_prefix("file://"))
        .or_else(|| uri.strip_prefix("file:"))?;
    // Percent-decoding.
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    let s = String::from_utf8(out).ok()?;
    // `file:///C:/x` on Windows.
    let s = if s.len() > 2 && s.as_bytes()[0] == b'/' && s.as_bytes()[2] == b':' {
        s[1..].to_string()
    } else {
        s
    };
    Some(PathBuf::from(s))
}

impl Instance {
    /// An instance over the FMU's resource folder; `expected_token` is the
    /// model description's instantiation token (or GUID), checked against the
    /// unit's. Failures are logged and returned as `None`.
    pub fn new(
        name: &str,
        expected_token: Option<&str>,
        resources: &Path,
        logging: bool,
        logger: Logger,
    ) -> Option<Self> {
        let fail = |m: String| {
            logger(Status::Error, "logStatusError", &format!("{name}: {m}"));
            None
        };
        let read = |f: &str| std::fs::read_to_string(resources.join(f));
        let kind = match read(UNIT_FILE) {
            Ok(k) => match UnitKind::from_name(k.trim()) {
                Ok(k) => k,
                Err(e) => return fail(e.to_string()),
            },
            Err(e) => {
                return fail(format!(
                    "cannot read {}: {e} (is this an FMU written by `mii fmu`?)",
                    resources.join(UNIT_FILE).display()
                ));
            }
        };
        let case_path = resources.join(CASE_FILE);
        let text = match read(CASE_FILE) {
            Ok(t) => t,
            Err(e) => return fail(format!("cannot read {}: {e}", case_path.display())),
        };
        let unit = match Unit::new(kind, &text, &case_path) {
            Ok(u) => u,
            Err(e) => return fail(e.to_string()),
        };
        let own = token(&unit);
        if let Some(t) = expected_token
            && t != own
        {
            return fail(format!(
                "instantiation token {t} does not match this library's {own}: the model \
                 description was written for other variables (another mii version?); \
                 export the FMU again with `mii fmu`"
            ));
        }
        Some(Self {
            name: name.to_string(),
            kind,
            text,
            case_path,
            unit,
            parameters: Vec::new(),
            inputs: Vec::new(),
            stale: false,
            logger,
            logging,
            phase: Phase::Instantiated,
            start: 0.0,
        })
    }

    fn log(&self, status: Status, message: &str) -> Status {
        if self.logging || status != Status::Ok {
            let category = match status {
                Status::Ok => "logEvents",
                Status::Warning => "logStatusWarning",
                Status::Discard => "logStatusDiscard",
                Status::Error => "logStatusError",
                Status::Fatal => "logStatusFatal",
            };
            (self.logger)(status, category, &format!("{}: {message}", self.name));
        }
        status
    }

    /// Refuse a call the unit does not support.
    pub fn unsupported(&self, what: &str) -> Status {
        self.log(
            Status::Error,
            &format!("{what} is not supported by this co-simulation FMU"),
        )
    }

    /// Turn debug logging on or off.
    pub fn set_logging(&mut self, on: bool) -> Status {
        self.logging = on;
        Status::Ok
    }

    /// Record the start time (FMI 2.0 `fmi2SetupExperiment`).
    pub fn setup(&mut self, start: f64) -> Status {
        if !start.is_finite() {
            return self.log(
                Status::Error,
                &format!("start time {start}: expected finite"),
            );
        }
        self.start = start;
        Status::Ok
    }

    /// Enter initialization mode.
    pub fn enter_initialization(&mut self) -> Status {
        if self.phase != Phase::Instantiated {
            return self.log(
                Status::Error,
                "enter initialization mode: only right after instantiation",
            );
        }
        self.phase = Phase::Initialization;
        Status::Ok
    }

    /// Build the unit (at the start time, with the parameters set so far).
    fn build(&mut self) -> Result<(), String> {
        let mut unit =
            Unit::new(self.kind, &self.text, &self.case_path).map_err(|e| e.to_string())?;
        for (vr, v) in &self.parameters {
            unit.set_real(*vr, *v).map_err(|e| e.to_string())?;
        }
        for (vr, v) in &self.inputs {
            unit.set_real(*vr, *v).map_err(|e| e.to_string())?;
        }
        unit.initialize(self.start).map_err(|e| e.to_string())?;
        self.unit = unit;
        self.stale = false;
        Ok(())
    }

    /// Leave initialization mode: the unit is built now (again, when a
    /// parameter changed after outputs were read in initialization mode).
    pub fn exit_initialization(&mut self) -> Status {
        if self.phase != Phase::Initialization {
            return self.log(
                Status::Error,
                "exit initialization mode: not in initialization mode",
            );
        }
        if (!self.unit.is_initialized() || self.stale)
            && let Err(e) = self.build()
        {
            return self.log(Status::Error, &e);
        }
        self.phase = Phase::Step;
        Status::Ok
    }

    /// Set variables.
    pub fn set(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        if vrs.len() != values.len() {
            return self.log(
                Status::Error,
                "set: as many values as value references expected",
            );
        }
        if self.phase == Phase::Terminated {
            return self.log(Status::Error, "set after terminate");
        }
        for (vr, v) in vrs.iter().zip(values) {
            let is_param = self
                .unit
                .variables()
                .get(*vr as usize)
                .is_some_and(|x| x.causality == mii::cosim::Causality::Parameter);
            if is_param && self.unit.is_initialized() && self.phase == Phase::Initialization {
                // Initialized early for outputs read in initialization mode:
                // rebuild at exit.
                self.parameters.push((*vr, *v));
                self.stale = true;
                continue;
            }
            if let Err(e) = self.unit.set_real(*vr, *v) {
                return self.log(Status::Error, &e.to_string());
            }
            if is_param {
                self.parameters.push((*vr, *v));
            } else if self.phase != Phase::Step {
                self.inputs.push((*vr, *v));
            }
        }
        Status::Ok
    }

    /// Get variables; in initialization mode the unit is built first, so
    /// outputs are the initial ones.
    pub fn get(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        if vrs.len() != values.len() {
            return self.log(
                Status::Error,
                "get: as many values as value references expected",
            );
        }
        if self.phase == Phase::Initialization
            && (!self.unit.is_initialized() || self.stale)
            && let Err(e) = self.build()
        {
            return self.log(Status::Error, &e);
        }
        for (vr, slot) in vrs.iter().zip(values.iter_mut()) {
            match self.unit.get_real(*vr) {
                Ok(v) => *slot = v,
                Err(e) => return self.log(Status::Error, &e.to_string()),
            }
        }
        Status::Ok
    }

    /// One communication step.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        if self.phase != Phase::Step {
            return self.log(
                Status::Error,
                "do step: not in step mode (initialize first)",
            );
        }
        match self.unit.do_step(t, h) {
            Ok(o) => {
                if self.logging && o.reason != mii::models::stepper::StopReason::Continue {
                    self.log(Status::Ok, &format!("t = {} s: {:?}", t + h, o.reason));
                }
                Status::Ok
            }
            Err(e) => self.log(Status::Error, &e.to_string()),
        }
    }

    /// Terminate.
    pub fn terminate(&mut self) -> Status {
        self.phase = Phase::Terminated;
        Status::Ok
    }

    /// Back to the state right after instantiation.
    pub fn reset(&mut self) -> Status {
        match Unit::new(self.kind, &self.text, &self.case_path) {
            Ok(u) => {
                self.unit = u;
                self.parameters.clear();
                self.inputs.clear();
                self.stale = false;
                self.phase = Phase::Instantiated;
                self.start = 0.0;
                Status::Ok
            }
            Err(e) => self.log(Status::Error, &e.to_string()),
        }
    }

    /// The unit (tests).
    pub fn unit(&self) -> &Unit {
        &self.unit
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::RefCell;
    use std::rc::Rc;

    fn resources(kind: &str) -> tempfile::TempDir {
        let d = tempfile::tempdir().unwrap();
        let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/graham-slung-load.toml");
        std::fs::copy(case, d.path().join(CASE_FILE)).unwrap();
        std::fs::write(d.path().join(UNIT_FILE), kind).unwrap();
        d
    }

    fn capture() -> (Logger, Rc<RefCell<Vec<String>>>) {
        let log = Rc::new(RefCell::new(Vec::new()));
        let l = log.clone();
        let logger: Logger =
            Box::new(move |_s: Status, _c: &str, m: &str| l.borrow_mut().push(m.to_string()));
        (logger, log)
    }

    #[test]
    fn a_model_description_of_other_variables_is_refused() {
        let d = resources("link");
        let (logger, log) = capture();
        assert!(Instance::new("x", Some("{mii-link-0.0.0-0}"), d.path(), false, logger).is_none());
        assert!(
            log.borrow()[0].contains("does not match"),
            "{:?}",
            log.borrow()
        );
        let unit = Unit::new(
            UnitKind::Link,
            &std::fs::read_to_string(d.path().join(CASE_FILE)).unwrap(),
            &d.path().join(CASE_FILE),
        )
        .unwrap();
        let (logger, _) = capture();
        assert!(Instance::new("x", Some(&token(&unit)), d.path(), false, logger).is_some());
    }

    #[test]
    fn the_state_machine_and_bad_calls_give_errors_not_panics() {
        let d = resources("slung");
        let (logger, log) = capture();
        let mut i = Instance::new("load", None, d.path(), false, logger).unwrap();
        assert_eq!(i.do_step(0.0, 0.01), Status::Error);
        assert_eq!(i.exit_initialization(), Status::Error);
        assert_eq!(i.set(&[1], &[]), Status::Error);
        assert_eq!(i.enter_initialization(), Status::Ok);
        let mut out = [0.0];
        let fz = i.unit().vr("reaction.fz").unwrap();
        // Outputs in initialization mode: the unit is built for them.
        assert_eq!(i.get(&[fz], &mut out), Status::Ok);
        assert!(
            out[0] > 100.0,
            "a 20 kg load hangs on its support: {}",
            out[0]
        );
        assert_eq!(i.exit_initialization(), Status::Ok);
        // Unconnected deck inputs: a still deck; the step succeeds.
        assert_eq!(i.do_step(0.0, 0.01), Status::Ok);
        assert_eq!(i.get(&[9999], &mut out), Status::Error);
        assert!(
            log.borrow()
                .iter()
                .any(|m| m.contains("unknown value reference"))
        );
        assert_eq!(i.reset(), Status::Ok);
        assert_eq!(i.do_step(0.0, 0.01), Status::Error);
    }

    #[test]
    fn resource_uris() {
        assert_eq!(
            resources_from_uri("file:///tmp/a%20b/resources/").unwrap(),
            PathBuf::from("/tmp/a b/resources/")
        );
        assert_eq!(
            resources_from_uri("file:/tmp/x").unwrap(),
            PathBuf::from("/tmp/x")
        );
        assert_eq!(
            resources_from_uri("file://localhost/tmp/x").unwrap(),
            PathBuf::from("/tmp/x")
        );
        assert!(resources_from_uri("http://x").is_none());
    }
}
