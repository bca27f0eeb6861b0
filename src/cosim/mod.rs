//! Co-simulation units: the models of a case as separate units with named,
//! typed inputs, outputs and parameters, stepped by an external master (an
//! FMI importer such as FMPy or libcosim, or the distributed run).
//!
//! This layer is pure Rust: no FFI, no middleware. The FMU crate (`fmu/`)
//! exports a [`Unit`] through the FMI C API; the distributed run wraps the
//! same [`Unit`] in a process. Both see exactly the same variables.
//!
//! # Unit kinds ([`UnitKind`])
//!
//! | kind | what | model |
//! |---|---|---|
//! | `graham` | the Graham block person (GRM3D) | [`crate::models::coupled::GrahamPerson`] |
//! | `pendulum` | the spatial inverted pendulum person (PSM3D/PND3D) | [`crate::models::pendulum::Pendulum`] |
//! | `slung` | the slung load (PND3D as a load) | [`crate::models::slung::SlungLoad`] |
//! | `cart` | the two-body cart (CRT3D) | [`crate::models::cart::Cart`] |
//! | `link` | the link between person and load (INTFRC) | [`crate::models::link::Link`] |
//! | `motion` | the ship-motion provider: motion file, sums of sines, sweep, generated seaway, still | [`crate::run::motion::prepare_motion`] |
//!
//! # Variables ([`catalogue()`], [`Unit::variables`])
//!
//! Every variable is a 64-bit float with a value reference `vr` equal to its
//! index in [`Unit::variables`]. `vr = 0` is the independent variable `time`
//! (s); the inputs and outputs of a kind follow in a fixed order (the same
//! for every case, so value references of inputs and outputs are stable);
//! the parameters come last and depend on the case.
//!
//! * Deck motion: the motion of the ship reference point G in IN at three
//!   instants, `ship.*` (the communication point `t`), `ship_mid.*`
//!   (`t + h/2`) and `ship_end.*` (`t + h`): `t` (s), `x y z` (m), `dx dy dz`
//!   (m/s), `ddx ddy ddz` (m/s^2), `roll pitch yaw` (rad), `droll dpitch
//!   dyaw` (rad/s), `ddroll ddpitch ddyaw` (rad/s^2), the columns of a motion
//!   file. Outputs of `motion`, inputs of the four model kinds. The ship
//!   motion is prescribed (nothing a unit does changes it), so the provider
//!   can publish the instants of the coming step: the model units integrate
//!   with RK4, whose stages need the deck at `t`, `t + h/2` and `t + h`,
//!   exactly as the monolithic run does. The provider's parameter `step` is
//!   the communication step `h` it publishes for; a model unit refuses a step
//!   whose deck-motion time stamps do not match `t`, `t + h/2`, `t + h`.
//! * Link force: the model units take `link.fx link.fy link.fz` (N, IN), the
//!   force of the link on them, held over the step; they output the position
//!   `attach.x attach.y attach.z` (m, IN) and velocity `attach.vx attach.vy
//!   attach.vz` (m/s, IN) of their link attachment point. The `link` unit
//!   takes the two attachment points (`p1.*`, `v1.*` on the person, `p2.*`,
//!   `v2.*` on the load) and outputs the force on each (`f1.*`, `f2.*`, N, IN),
//!   the tension, length, extension, extension rate and regime.
//! * Reactions: the model units output the reaction of the deck (for a
//!   slung load, of its support) on the model at its station point A,
//!   `reaction.fx fy fz` (N) and `reaction.mx my mz` (N m), MO components,
//!   and their model channels (`qi`, `qj`, `tau_i`, `cart_x`, ...), plus
//!   `fallen` (1 after a fall) and `events` (number of steps with a model
//!   event).
//!
//! Outputs are direct functions of the unit's state and its current inputs
//! ("direct feedthrough"): after [`Unit::set_real`] of an input, the next
//! [`Unit::get_real`] of an output reflects it. Between a step and the next
//! `ship.*` inputs, a model unit evaluates its outputs at the deck motion
//! `ship_end.*` of the step just taken (the deck at the unit's new time), so
//! masters that read outputs right after stepping (Jacobi masters such as
//! libcosim) see consistent attachment points.
//!
//! # Parameters ([`params`])
//!
//! The parameters are the case-file fields, named as in the case file
//! (`stability.mass`, `station.position[2]`, `link.stiffness_tension`,
//! `motion.sines[3].amplitude`), in the case file's units (degrees where the
//! field name ends in `_deg`), with the case's values as start values: every
//! number written in the case's tables that the unit uses (`[station]`,
//! `[stability]` and `link.person_point` for a person; `[load]` and
//! `link.load_point` for a load; `[link]`; `[motion]`, `run.start` and
//! `run.duration` for the motion provider). Fields the case leaves out keep
//! their defaults; text fields (`model`, `mode`, the motion file name) stay as
//! in the case. Parameters can be set between [`Unit::new`] and
//! [`Unit::initialize`]; initialization writes them into the case and
//! resolves it with the case reader, so the validation and messages are the
//! case file's.
//!
//! # Coupling and the held scheme ([`master`])
//!
//! Units exchange once per communication step: at each point `t` the master
//! passes the motion provider's outputs to the model units, their attachment
//! points to the link, the link forces back to the models, then steps every
//! unit from `t` to `t + h`. The link force is thereby computed from the
//! states at `t` and held over the step: exactly
//! [`crate::models::coupled::CouplingScheme::HeldForce`] (`[run] coupling =
//! "held"`), first order in `h`. [`master::HeldMaster`] is that master in
//! Rust; it reproduces `mii run` of a held case to rounding.

pub mod catalogue;
pub mod master;
pub mod params;
pub mod unit;

pub use catalogue::{Causality, UnitKind, Variability, Variable, catalogue};
pub use master::{Connection, HeldMaster, Role, wiring};
pub use unit::{StepOutcome, Unit};
